/*
 * texture.h: textures the texturing conformance programs share (t*.c). Each fills an RGBA
 * image with a pattern that makes filtering, wrapping and level selection visible.
 */
#ifndef ILLUM_TEXTURE_H
#define ILLUM_TEXTURE_H

#include <GL/gl.h>

/* An n x n checkerboard of c x c texel squares in two colours, alpha varying along x. */
static void checker_rgba(unsigned char *img, int n, int c, const unsigned char a[3], const unsigned char b[3])
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            const unsigned char *k = ((i / c + j / c) % 2) ? a : b;
            unsigned char *p = img + 4 * (j * n + i);
            p[0] = k[0];
            p[1] = k[1];
            p[2] = k[2];
            p[3] = (unsigned char)(n > 1 ? 255 * i / (n - 1) : 255);
        }
}

/* A smooth image: red along x, green along y, blue in a diagonal stripe, alpha in rings. */
static void gradient_rgba(unsigned char *img, int w, int h)
{
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            unsigned char *p = img + 4 * (j * w + i);
            p[0] = (unsigned char)(255 * i / (w - 1));
            p[1] = (unsigned char)(255 * j / (h - 1));
            p[2] = (unsigned char)(((i + j) % 8) * 32);
            int dx = 2 * i - w, dy = 2 * j - h;
            p[3] = (unsigned char)((dx * dx + dy * dy) % 256);
        }
}

/* glTexParameteri of the four usual parameters of the 2D target. */
static void params_2d(GLint min, GLint mag, GLint wrap_s, GLint wrap_t)
{
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, mag);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap_s);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap_t);
}

/* A quad over [-1, 1]^2 at z = 0 with texture coordinates (s0, t0) .. (s1, t1) and a colour
 * per corner. */
static void textured_quad(float s0, float t0, float s1, float t1, const float colors[4][4])
{
    const float xy[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    const float st[4][2] = {{s0, t0}, {s1, t0}, {s1, t1}, {s0, t1}};
    glBegin(GL_QUADS);
    for (int k = 0; k < 4; k++) {
        if (colors)
            glColor4fv(colors[k]);
        glTexCoord2fv(st[k]);
        glVertex2fv(xy[k]);
    }
    glEnd();
}

#endif
