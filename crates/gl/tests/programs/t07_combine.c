/* t07. GL_COMBINE (GL 1.5 §3.8.13, Tables 3.24-3.25): a grid of 64 cells, each a quad textured
 * on three units. Unit 0 modulates a smooth gradient by the smooth primary colour; unit 1 runs
 * GL_COMBINE with RGB function i % 8 (REPLACE, MODULATE, ADD, ADD_SIGNED, INTERPOLATE,
 * SUBTRACT, DOT3_RGB, DOT3_RGBA), alpha function (i / 8) % 6, and sources, operands and scales
 * cycling with different strides, so that every source (TEXTURE, CONSTANT, PRIMARY_COLOR,
 * PREVIOUS and the crossbar's TEXTURE0 and TEXTURE1), every operand and every RGB_SCALE and
 * ALPHA_SCALE (1, 2, 4) meets several functions. The frame shows RGB only, so unit 2 shows
 * unit 1's alpha as grey in every other cell (a checkerboard) and passes RGB on elsewhere.
 * Some quads are rotated out of the view volume, which makes Mesa split them along the other
 * diagonal (assembly.rs). */
#define NAME "t07_combine"
#define WIDTH 256
#define HEIGHT 256
#define GL_GLEXT_PROTOTYPES
#include "common.h"
#include "texture.h"
#include <GL/glext.h>

static GLuint tex[2];

static void setup(void)
{
    unsigned char grad[16 * 16 * 4], check[8 * 8 * 4];
    const unsigned char a[3] = {230, 40, 90}, b[3] = {20, 180, 250};
    gradient_rgba(grad, 16, 16);
    checker_rgba(check, 8, 2, a, b);
    glGenTextures(2, tex);
    for (int u = 0; u < 3; u++) {
        glActiveTexture(GL_TEXTURE0 + u);
        glBindTexture(GL_TEXTURE_2D, tex[u == 1]);
        glEnable(GL_TEXTURE_2D);
    }
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 16, 16, 0, GL_RGBA, GL_UNSIGNED_BYTE, grad);
    params_2d(GL_LINEAR, GL_LINEAR, GL_REPEAT, GL_REPEAT);
    glBindTexture(GL_TEXTURE_2D, tex[1]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 8, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, check);
    params_2d(GL_LINEAR, GL_LINEAR, GL_REPEAT, GL_REPEAT);
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glShadeModel(GL_SMOOTH);
}

static const GLenum rgb_fns[8] = {GL_REPLACE, GL_MODULATE, GL_ADD, GL_ADD_SIGNED,
                                  GL_INTERPOLATE, GL_SUBTRACT, GL_DOT3_RGB, GL_DOT3_RGBA};
static const GLenum sources[6] = {GL_TEXTURE, GL_CONSTANT, GL_PRIMARY_COLOR, GL_PREVIOUS, GL_TEXTURE0, GL_TEXTURE1};
static const GLenum operands[4] = {GL_SRC_COLOR, GL_ONE_MINUS_SRC_COLOR, GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA};
static const float scales[3] = {1.0f, 2.0f, 4.0f};

static void draw(void)
{
    const float colors[4][4] = {
        {0.9f, 0.2f, 0.4f, 0.8f}, {0.3f, 0.8f, 0.1f, 0.3f}, {0.1f, 0.5f, 0.9f, 1.0f}, {0.7f, 0.7f, 0.6f, 0.5f}};
    for (int i = 0; i < 64; i++) {
        cell(i, 8, 8);
        glActiveTexture(GL_TEXTURE1);
        const float constant[4] = {0.25f + 0.1f * (i % 5), 0.6f, 0.9f - 0.1f * (i % 7), 0.2f + 0.1f * (i % 6)};
        glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, constant);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
        glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, rgb_fns[i % 8]);
        glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, rgb_fns[(i / 8) % 6]);
        for (int k = 0; k < 3; k++) {
            glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_RGB + k, sources[(i + 2 * k + i / 8) % 6]);
            glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB + k, operands[(i / 2 + k + i / 16) % 4]);
            glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_ALPHA + k, sources[(5 * i + k) % 6]);
            glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA + k, operands[2 + (i / 3 + k) % 2]);
        }
        glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, scales[(i / 8 + i) % 3]);
        glTexEnvf(GL_TEXTURE_ENV, GL_ALPHA_SCALE, scales[(i / 4) % 3]);
        /* Unit 2: every other cell shows unit 1's alpha as grey, the others pass RGB on. */
        glActiveTexture(GL_TEXTURE2);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
        glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_REPLACE);
        glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_RGB, GL_PREVIOUS);
        glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, ((i + i / 8) % 2) ? GL_SRC_ALPHA : GL_SRC_COLOR);
        glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_REPLACE);
        glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_ALPHA, GL_PREVIOUS);
        glActiveTexture(GL_TEXTURE0);
        glRotatef(5.0f * (i % 3), 0, 0, 1);
        const float xy[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        const float st[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        glBegin(GL_QUADS);
        for (int k = 0; k < 4; k++) {
            glColor4fv(colors[(k + i) % 4]);
            glMultiTexCoord2f(GL_TEXTURE0, st[k][0], st[k][1]);
            glMultiTexCoord2f(GL_TEXTURE1, 0.1f + 1.3f * st[k][0], 0.2f + 1.1f * st[k][1]);
            glMultiTexCoord2f(GL_TEXTURE2, 0.5f, 0.5f);
            glVertex2fv(xy[k]);
        }
        glEnd();
    }
}
