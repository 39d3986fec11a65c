/* t06. Multitexture (GL 1.3, §2.7, §3.8.16) on four units: a base texture modulated by a light
 * map (unit 1, its own coordinates and texture matrix), a detail texture added (unit 2), and a
 * 1D ramp from generated coordinates (unit 3); immediate mode with glMultiTexCoord, and the
 * same from texture coordinate arrays of each unit (glClientActiveTexture, glTexCoordPointer,
 * glDrawArrays), with units switched off one by one. */
#define NAME "t06_multitexture"
#define WIDTH 192
#define HEIGHT 128
#include "common.h"
#include "texture.h"

static GLuint tex[4];

static void setup(void)
{
    static unsigned char base[32 * 32 * 4], light[16 * 16 * 4], detail[8 * 8 * 4], ramp[16 * 4];
    const unsigned char a[3] = {220, 180, 120}, b[3] = {120, 80, 60};
    checker_rgba(base, 32, 4, a, b);
    for (int j = 0; j < 16; j++)
        for (int i = 0; i < 16; i++) {
            int dx = i - 8, dy = j - 8;
            int v = 255 - (dx * dx + dy * dy) * 3;
            unsigned char *p = light + 4 * (j * 16 + i);
            p[0] = p[1] = p[2] = (unsigned char)(v < 40 ? 40 : v);
            p[3] = 255;
        }
    gradient_rgba(detail, 8, 8);
    for (int i = 0; i < 64; i++)
        for (int c = 0; c < 3; c++)
            detail[4 * i + c] /= 5;
    for (int i = 0; i < 16; i++) {
        ramp[4 * i] = (unsigned char)(i * 16);
        ramp[4 * i + 1] = 255;
        ramp[4 * i + 2] = (unsigned char)(255 - i * 16);
        ramp[4 * i + 3] = 255;
    }
    glGenTextures(4, tex);
    const GLint modes[4] = {GL_REPLACE, GL_MODULATE, GL_ADD, GL_MODULATE};
    for (int u = 0; u < 4; u++) {
        glActiveTexture(GL_TEXTURE0 + u);
        GLenum target = u == 3 ? GL_TEXTURE_1D : GL_TEXTURE_2D;
        glBindTexture(target, tex[u]);
        glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(target, GL_TEXTURE_MAG_FILTER, u == 0 ? GL_NEAREST : GL_LINEAR);
        glTexParameteri(target, GL_TEXTURE_WRAP_S, u == 1 ? GL_CLAMP_TO_EDGE : GL_REPEAT);
        glTexParameteri(target, GL_TEXTURE_WRAP_T, u == 1 ? GL_CLAMP_TO_EDGE : GL_REPEAT);
        if (u == 0)
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 32, 32, 0, GL_RGBA, GL_UNSIGNED_BYTE, base);
        else if (u == 1)
            glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, 16, 16, 0, GL_RGBA, GL_UNSIGNED_BYTE, light);
        else if (u == 2)
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 8, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, detail);
        else
            glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA, 16, 0, GL_RGBA, GL_UNSIGNED_BYTE, ramp);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, modes[u]);
        glEnable(target);
    }
    /* Unit 1's coordinates through its texture matrix; unit 3's generated from x. */
    glActiveTexture(GL_TEXTURE1);
    glMatrixMode(GL_TEXTURE);
    glTranslatef(0.5f, 0.5f, 0.0f);
    glRotatef(25.0f, 0, 0, 1);
    glScalef(1.3f, 1.3f, 1.0f);
    glTranslatef(-0.5f, -0.5f, 0.0f);
    glMatrixMode(GL_MODELVIEW);
    glActiveTexture(GL_TEXTURE3);
    const float plane[4] = {0.4f, 0.1f, 0.0f, 0.5f};
    glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
    glTexGenfv(GL_S, GL_OBJECT_PLANE, plane);
    glEnable(GL_TEXTURE_GEN_S);
    glActiveTexture(GL_TEXTURE0);
}

static void immediate(void)
{
    const float xy[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    glBegin(GL_QUADS);
    for (int k = 0; k < 4; k++) {
        float s = (xy[k][0] + 1) / 2, t = (xy[k][1] + 1) / 2;
        glMultiTexCoord2f(GL_TEXTURE0, 2 * s, 2 * t);
        glMultiTexCoord2f(GL_TEXTURE1, s, t);
        glMultiTexCoord2f(GL_TEXTURE2, 3 * s + 0.1f, 3 * t);
        glVertex2fv(xy[k]);
    }
    glEnd();
}

static void arrays(void)
{
    static const float xy[8] = {-1, -1, 1, -1, 1, 1, -1, 1};
    static const float tc0[8] = {0, 0, 2, 0, 2, 2, 0, 2};
    static const float tc1[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    static const short tc2[8] = {0, 0, 3, 0, 3, 3, 0, 3};
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(2, GL_FLOAT, 0, xy);
    glClientActiveTexture(GL_TEXTURE0);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glTexCoordPointer(2, GL_FLOAT, 0, tc0);
    glClientActiveTexture(GL_TEXTURE1);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glTexCoordPointer(3, GL_FLOAT, 0, tc1);
    glClientActiveTexture(GL_TEXTURE2);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glTexCoordPointer(2, GL_SHORT, 0, tc2);
    glDrawArrays(GL_QUADS, 0, 4);
    for (int u = 2; u >= 0; u--) {
        glClientActiveTexture(GL_TEXTURE0 + u);
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    glDisableClientState(GL_VERTEX_ARRAY);
}

static void draw(void)
{
    for (int i = 0; i < 6; i++) {
        cell(i, 3, 2);
        glRotatef(9.0f * i, 0, 0, 1);
        glScalef(0.7f, 0.7f, 1.0f);
        /* Cells 1 and 4 without the 1D unit, 2 and 5 without the detail unit too. */
        for (int u = 0; u < 4; u++) {
            glActiveTexture(GL_TEXTURE0 + u);
            GLboolean on = !(u == 3 && i % 3 >= 1) && !(u == 2 && i % 3 == 2);
            GLenum target = u == 3 ? GL_TEXTURE_1D : GL_TEXTURE_2D;
            if (on)
                glEnable(target);
            else
                glDisable(target);
        }
        glActiveTexture(GL_TEXTURE0);
        if (i < 3)
            immediate();
        else
            arrays();
    }
}
