/* t12. The colour sum after texturing (GL 1.5 §3.9): lit, textured spheres with
 * GL_SEPARATE_SPECULAR_COLOR (the specular added after GL_MODULATE, so highlights stay white
 * on a dark texture) and with GL_SINGLE_COLOR (the specular modulated too), and unlit quads with
 * GL_COLOR_SUM and a secondary colour per vertex over REPLACE and MODULATE textures, with fog
 * after the sum in the last cell (with sums below 1: llvmpipe fogs an unclamped sum,
 * mesa_deviations.c, check 5). */
#define NAME "t12_color_sum"
#define WIDTH 160
#define HEIGHT 96
#define GL_GLEXT_PROTOTYPES
#include "common.h"
#include "texture.h"
#include <GL/glext.h>

static void setup(void)
{
    static unsigned char img[16 * 16 * 4];
    const unsigned char a[3] = {40, 60, 200}, b[3] = {200, 120, 30};
    checker_rgba(img, 16, 4, a, b);
    GLuint tex;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 16, 16, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    params_2d(GL_LINEAR, GL_LINEAR, GL_REPEAT, GL_REPEAT);
    glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 0.4f, 0.6f, 1.0f, 0.0f);
    light4(GL_LIGHT0, GL_SPECULAR, 1.0f, 1.0f, 1.0f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.9f, 0.9f, 0.9f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 20.0f);
    glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
    glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
    GLfloat sp[4] = {1.5f, 0.0f, 0.0f, 0.5f}, tp[4] = {0.0f, 1.5f, 0.0f, 0.5f};
    glTexGenfv(GL_S, GL_OBJECT_PLANE, sp);
    glTexGenfv(GL_T, GL_OBJECT_PLANE, tp);
    GLfloat fog[4] = {0.8f, 0.7f, 0.6f, 1.0f};
    glFogfv(GL_FOG_COLOR, fog);
    glFogi(GL_FOG_MODE, GL_LINEAR);
    glFogf(GL_FOG_START, 0.0f);
    glFogf(GL_FOG_END, 2.0f);
}

static void quad(float k)
{
    glBegin(GL_QUADS);
    glColor3f(0.9f, 0.9f, 0.9f);
    glSecondaryColor3f(0.5f * k, 0.0f, 0.0f);
    glTexCoord2f(0, 0);
    glVertex3f(-1, -1, 0.5f);
    glSecondaryColor3f(0.0f, 0.6f * k, 0.0f);
    glTexCoord2f(2, 0);
    glVertex3f(1, -1, 0.5f);
    glSecondaryColor3f(0.0f, 0.0f, 0.7f * k);
    glTexCoord2f(2, 2);
    glVertex3f(1, 1, -1.0f);
    glSecondaryColor3f(0.3f * k, 0.3f * k, 0.3f * k);
    glTexCoord2f(0, 2);
    glVertex3f(-1, 1, -1.0f);
    glEnd();
}

static void draw(void)
{
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    /* Lit spheres: separate specular, single colour, and separate with a REPLACE texture. */
    static const GLint control[3] = {GL_SEPARATE_SPECULAR_COLOR, GL_SINGLE_COLOR, GL_SEPARATE_SPECULAR_COLOR};
    glEnable(GL_TEXTURE_GEN_S);
    glEnable(GL_TEXTURE_GEN_T);
    glEnable(GL_LIGHTING);
    for (int i = 0; i < 3; i++) {
        cell(i, 4, 2);
        glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, control[i]);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, i == 2 ? GL_REPLACE : GL_MODULATE);
        tetra_sphere(4);
    }
    glDisable(GL_LIGHTING);
    glDisable(GL_TEXTURE_GEN_S);
    glDisable(GL_TEXTURE_GEN_T);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);
    /* Unlit: GL_COLOR_SUM off and on, over MODULATE and REPLACE, then with fog. */
    for (int i = 0; i < 5; i++) {
        cell(3 + i, 4, 2);
        if (i >= 1)
            glEnable(GL_COLOR_SUM);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, i == 2 ? GL_REPLACE : GL_MODULATE);
        if (i == 4)
            glEnable(GL_FOG);
        quad(i == 4 ? 0.3f : 1.0f);
        glDisable(GL_FOG);
        glDisable(GL_COLOR_SUM);
    }
    glDisable(GL_TEXTURE_2D);
}
