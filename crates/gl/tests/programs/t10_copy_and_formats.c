/* t10. Texture images from the framebuffer and from memory in several layouts and formats
 * (GL 1.5 §3.6, §3.8.1-3.8.2): a 4x4 grid of quads, each textured (GL_REPLACE, blended by
 * its alpha over the grey-blue background, so that alpha shows) with
 *  - 0-2: glCopyTexImage2D of a smooth pattern drawn first (as GL_RGB and GL_LUMINANCE) and
 *    glCopyTexSubImage2D of it into a checker texture;
 *  - 3: glTexSubImage2D under the unpack state: GL_UNPACK_ALIGNMENT 8, ROW_LENGTH,
 *    SKIP_ROWS, SKIP_PIXELS;
 *  - 4-9: packed types UNSIGNED_SHORT_5_6_5, _4_4_4_4, _5_5_5_1, UNSIGNED_INT_8_8_8_8_REV
 *    (GL_BGRA), _2_10_10_10_REV, and GL_BGRA bytes;
 *  - 10-15: internal formats LUMINANCE, LUMINANCE_ALPHA, INTENSITY, ALPHA, RGB5, RGBA4 of the
 *    same RGBA bytes. */
#define NAME "t10_copy_and_formats"
#define WIDTH 192
#define HEIGHT 192
#define GL_GLEXT_PROTOTYPES
#include "common.h"
#include "texture.h"
#include <GL/glext.h>

#define N 16
static GLuint tex[16];
static unsigned char rgba[N * N * 4];

static void setup(void)
{
    gradient_rgba(rgba, N, N);
    glGenTextures(16, tex);
    static unsigned short s565[N * N], s4444[N * N], s5551[N * N];
    static unsigned int rev8[N * N], rev10[N * N];
    static unsigned char bgra[N * N * 4];
    for (int t = 0; t < N * N; t++) {
        const unsigned char *p = rgba + 4 * t;
        unsigned r = p[0], g = p[1], b = p[2], a = p[3];
        s565[t] = (unsigned short)(((r >> 3) << 11) | ((g >> 2) << 5) | (b >> 3));
        s4444[t] = (unsigned short)(((r >> 4) << 12) | ((g >> 4) << 8) | ((b >> 4) << 4) | (a >> 4));
        s5551[t] = (unsigned short)(((r >> 3) << 11) | ((g >> 3) << 6) | ((b >> 3) << 1) | (a >> 7));
        /* 8_8_8_8_REV with BGRA: B in the lowest byte, then G, R, A. */
        rev8[t] = (a << 24) | (r << 16) | (g << 8) | b;
        /* 2_10_10_10_REV with RGBA: R in the lowest 10 bits. */
        rev10[t] = ((a >> 6) << 30) | ((b * 4 + (b >> 6)) << 20) | ((g * 4 + (g >> 6)) << 10) | (r * 4 + (r >> 6));
        bgra[4 * t] = (unsigned char)b;
        bgra[4 * t + 1] = (unsigned char)g;
        bgra[4 * t + 2] = (unsigned char)r;
        bgra[4 * t + 3] = (unsigned char)a;
    }
    const void *packed[6] = {s565, s4444, s5551, rev8, rev10, bgra};
    const GLenum formats[6] = {GL_RGB, GL_RGBA, GL_RGBA, GL_BGRA, GL_RGBA, GL_BGRA};
    const GLenum types[6] = {GL_UNSIGNED_SHORT_5_6_5, GL_UNSIGNED_SHORT_4_4_4_4, GL_UNSIGNED_SHORT_5_5_5_1,
                             GL_UNSIGNED_INT_8_8_8_8_REV, GL_UNSIGNED_INT_2_10_10_10_REV, GL_UNSIGNED_BYTE};
    for (int k = 0; k < 6; k++) {
        glBindTexture(GL_TEXTURE_2D, tex[4 + k]);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, N, N, 0, formats[k], types[k], packed[k]);
    }
    const GLint internals[6] = {GL_LUMINANCE, GL_LUMINANCE_ALPHA, GL_INTENSITY, GL_ALPHA, GL_RGB5, GL_RGBA4};
    for (int k = 0; k < 6; k++) {
        glBindTexture(GL_TEXTURE_2D, tex[10 + k]);
        glTexImage2D(GL_TEXTURE_2D, 0, internals[k], N, N, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    }
    /* The unpack state: a 5x4 RGB block taken from a 12-pixel-wide image with rows padded to
     * 8 bytes, 2 rows and 3 pixels in, into an opaque checker. */
    static unsigned char check[N * N * 4], big[12 * 3 * 8 * 2 + 64];
    const unsigned char ca[3] = {240, 240, 240}, cb[3] = {60, 60, 60};
    checker_rgba(check, N, 4, ca, cb);
    for (int t = 0; t < N * N; t++)
        check[4 * t + 3] = 255;
    for (int j = 0; j < 8; j++)
        for (int i = 0; i < 40; i++)
            big[j * 40 + i] = (unsigned char)((i * 37 + j * 71) % 256);
    glBindTexture(GL_TEXTURE_2D, tex[3]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, N, N, 0, GL_RGBA, GL_UNSIGNED_BYTE, check);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 8);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 12);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 2);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 3);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 6, 9, 5, 4, GL_RGB, GL_UNSIGNED_BYTE, big);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
    glBindTexture(GL_TEXTURE_2D, tex[2]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, N, N, 0, GL_RGBA, GL_UNSIGNED_BYTE, check);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glClearColor(0.25f, 0.3f, 0.45f, 1.0f);
}

/* A smooth triangle pattern in the bottom-left 32x32 pixels, to copy from. */
static void pattern(void)
{
    glViewport(0, 0, 32, 32);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glBegin(GL_TRIANGLES);
    glColor3f(1.0f, 0.1f, 0.1f);
    glVertex2f(-1.0f, -1.0f);
    glColor3f(0.1f, 1.0f, 0.2f);
    glVertex2f(1.0f, -0.6f);
    glColor3f(0.2f, 0.3f, 1.0f);
    glVertex2f(-0.2f, 1.0f);
    glColor3f(1.0f, 1.0f, 0.0f);
    glVertex2f(1.0f, 1.0f);
    glColor3f(0.0f, 1.0f, 1.0f);
    glVertex2f(0.2f, 1.0f);
    glColor3f(1.0f, 0.0f, 1.0f);
    glVertex2f(1.0f, 0.0f);
    glEnd();
}

static void draw(void)
{
    pattern();
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    glCopyTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 0, 0, 32, 32, 0);
    glBindTexture(GL_TEXTURE_2D, tex[1]);
    glCopyTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, 8, 4, 16, 16, 0);
    glBindTexture(GL_TEXTURE_2D, tex[2]);
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 3, 5, 10, 12, 9, 7);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glColor3f(1.0f, 1.0f, 1.0f);
    glEnable(GL_TEXTURE_2D);
    glEnable(GL_BLEND);
    for (int i = 0; i < 16; i++) {
        cell(i, 4, 4);
        glBindTexture(GL_TEXTURE_2D, tex[i]);
        GLint filter = (i % 3 == 1) ? GL_LINEAR : GL_NEAREST;
        params_2d(filter, filter, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_EDGE);
        glRotatef(4.0f * (i % 3), 0, 0, 1);
        glScalef(0.85f, 0.85f, 1.0f);
        textured_quad(0.0f, 0.0f, 1.0f, 1.0f, NULL);
    }
    glDisable(GL_BLEND);
    glDisable(GL_TEXTURE_2D);
}
