/* f01. Every blend factor (GL 1.5 Table 4.1/4.2) as source and as destination factor: a 15 x 15
 * grid, source factor by column, destination factor by row. In each cell a destination quad with
 * smoothly varying colour and alpha (the window has an alpha buffer) is drawn first, then a
 * source quad with other smooth colours and alphas is blended over it with glBlendColor set, so
 * that every factor meets a range of 8-bit values. */
#define NAME "f01_blend_factors"
#define WIDTH 240
#define HEIGHT 240
#define DISPLAY_MODE (GLUT_DOUBLE | GLUT_RGBA | GLUT_ALPHA | GLUT_DEPTH)
#include "common.h"

static const GLenum factors[15] = {
    GL_ZERO, GL_ONE, GL_SRC_COLOR, GL_ONE_MINUS_SRC_COLOR, GL_DST_COLOR, GL_ONE_MINUS_DST_COLOR,
    GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_DST_ALPHA, GL_ONE_MINUS_DST_ALPHA, GL_CONSTANT_COLOR,
    GL_ONE_MINUS_CONSTANT_COLOR, GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA, GL_SRC_ALPHA_SATURATE,
};

static void quad(const float c[4][4])
{
    static const float xy[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    glBegin(GL_QUADS);
    for (int i = 0; i < 4; i++) {
        glColor4fv(c[i]);
        glVertex2fv(xy[i]);
    }
    glEnd();
}

static void setup(void)
{
    glClearColor(0.2f, 0.3f, 0.4f, 0.5f);
    glBlendColor(0.3f, 0.6f, 0.9f, 0.45f);
}

static void draw(void)
{
    static const float dst[4][4] = {{0.9f, 0.1f, 0.5f, 0.2f}, {0.2f, 0.8f, 0.3f, 0.9f},
                                    {0.6f, 0.4f, 1.0f, 0.6f}, {0.0f, 0.7f, 0.1f, 0.0f}};
    static const float src[4][4] = {{0.1f, 0.9f, 0.7f, 1.0f}, {1.0f, 0.3f, 0.2f, 0.1f},
                                    {0.4f, 0.0f, 0.9f, 0.7f}, {0.8f, 0.6f, 0.3f, 0.35f}};
    for (int d = 0; d < 15; d++)
        for (int s = 0; s < 15; s++) {
            cell(d * 15 + s, 15, 15);
            glDisable(GL_BLEND);
            quad(dst);
            glEnable(GL_BLEND);
            glBlendFunc(factors[s], factors[d]);
            quad(src);
        }
    glDisable(GL_BLEND);
}
