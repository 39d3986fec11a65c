/* t05. Texture coordinate generation (GL 1.5 §2.10.4): GL_SPHERE_MAP on lit spheres (the
 * classic environment map, with GL_MODULATE), GL_OBJECT_LINEAR and GL_EYE_LINEAR planes (the
 * eye plane taken through the modelview of its glTexGen call), and the texture matrix
 * scaling and rotating generated coordinates. */
#define NAME "t05_texgen_sphere"
#define WIDTH 192
#define HEIGHT 128
#include "common.h"
#include "texture.h"

static void setup(void)
{
    static unsigned char img[64 * 64 * 4];
    gradient_rgba(img, 64, 64);
    for (int j = 0; j < 64; j++)
        for (int i = 0; i < 64; i++)
            if ((i / 8 + j / 8) % 2)
                img[4 * (j * 64 + i) + 2] = 255;
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 64, 64, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    params_2d(GL_LINEAR, GL_LINEAR, GL_REPEAT, GL_REPEAT);
    glEnable(GL_TEXTURE_2D);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);
    light4(GL_LIGHT0, GL_POSITION, 0.4f, 0.6f, 1.0f, 0.0f);
}

static void draw(void)
{
    const float eye_plane[4] = {0.5f, 0.25f, 0.0f, 0.5f}, obj_plane[4] = {0.0f, 0.7f, 0.4f, 0.3f};
    for (int i = 0; i < 6; i++) {
        cell(i, 3, 2);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, i < 3 ? GL_MODULATE : GL_REPLACE);
        GLint mode = i % 3 == 0 ? GL_SPHERE_MAP : (i % 3 == 1 ? GL_OBJECT_LINEAR : GL_EYE_LINEAR);
        glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, mode);
        glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, mode);
        if (mode == GL_OBJECT_LINEAR) {
            glTexGenfv(GL_S, GL_OBJECT_PLANE, obj_plane);
            glTexGenfv(GL_T, GL_OBJECT_PLANE, eye_plane);
        } else if (mode == GL_EYE_LINEAR) {
            glPushMatrix();
            glRotatef(30.0f, 0, 0, 1);
            glTexGenfv(GL_S, GL_EYE_PLANE, eye_plane);
            glTexGenfv(GL_T, GL_EYE_PLANE, obj_plane);
            glPopMatrix();
        }
        glEnable(GL_TEXTURE_GEN_S);
        glEnable(GL_TEXTURE_GEN_T);
        if (i >= 3) {
            glMatrixMode(GL_TEXTURE);
            glLoadIdentity();
            glTranslatef(0.5f, 0.5f, 0.0f);
            glRotatef(20.0f * i, 0, 0, 1);
            glScalef(1.5f, 1.5f, 1.0f);
            glMatrixMode(GL_MODELVIEW);
        }
        glRotatef(20.0f * i, 1.0f, 0.5f, 0.0f);
        tetra_sphere(4);
        glMatrixMode(GL_TEXTURE);
        glLoadIdentity();
        glMatrixMode(GL_MODELVIEW);
    }
}
