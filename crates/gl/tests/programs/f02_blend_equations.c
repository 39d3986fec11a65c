/* f02. The blend equations (GL_FUNC_ADD, GL_FUNC_SUBTRACT, GL_FUNC_REVERSE_SUBTRACT, GL_MIN,
 * GL_MAX), glBlendEquationSeparate and glBlendFuncSeparate, and blending reading the alpha
 * buffer: rows of cells, each a smooth destination and a smooth source blended over it. */
#define NAME "f02_blend_equations"
#define WIDTH 160
#define HEIGHT 128
#define DISPLAY_MODE (GLUT_DOUBLE | GLUT_RGBA | GLUT_ALPHA | GLUT_DEPTH)
#include "common.h"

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
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
}

static void draw(void)
{
    static const float dst[4][4] = {{0.9f, 0.1f, 0.5f, 0.2f}, {0.2f, 0.8f, 0.3f, 0.9f},
                                    {0.6f, 0.4f, 1.0f, 0.6f}, {0.0f, 0.7f, 0.1f, 0.0f}};
    static const float src[4][4] = {{0.1f, 0.9f, 0.7f, 1.0f}, {1.0f, 0.3f, 0.2f, 0.1f},
                                    {0.4f, 0.0f, 0.9f, 0.7f}, {0.8f, 0.6f, 0.3f, 0.35f}};
    static const GLenum eq[5] = {GL_FUNC_ADD, GL_FUNC_SUBTRACT, GL_FUNC_REVERSE_SUBTRACT, GL_MIN, GL_MAX};
    int n = 0;
    /* Row 1: each equation with SRC_ALPHA, ONE_MINUS_SRC_ALPHA. */
    for (int e = 0; e < 5; e++, n++) {
        cell(n, 5, 4);
        glDisable(GL_BLEND);
        quad(dst);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glBlendEquation(eq[e]);
        quad(src);
    }
    /* Row 2: each equation with ONE, ONE (saturating sums and differences). */
    for (int e = 0; e < 5; e++, n++) {
        cell(n, 5, 4);
        glDisable(GL_BLEND);
        quad(dst);
        glEnable(GL_BLEND);
        glBlendFunc(GL_ONE, GL_ONE);
        glBlendEquation(eq[e]);
        quad(src);
    }
    /* Row 3: separate equations for RGB and alpha; alpha is then shown as grey in row 4. */
    for (int e = 0; e < 5; e++, n++) {
        cell(n, 5, 4);
        glDisable(GL_BLEND);
        quad(dst);
        glEnable(GL_BLEND);
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_DST_ALPHA, GL_ONE_MINUS_DST_ALPHA, GL_SRC_COLOR);
        glBlendEquationSeparate(eq[e], eq[(e + 2) % 5]);
        quad(src);
        /* Show the alpha just written: multiply a white quad by DST_ALPHA into row 4. */
    }
    glBlendEquation(GL_FUNC_ADD);
    for (int e = 0; e < 5; e++, n++) {
        cell(n, 5, 4);
        glDisable(GL_BLEND);
        quad(dst);
        glEnable(GL_BLEND);
        glBlendFuncSeparate(GL_ONE, GL_ZERO, GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glBlendEquationSeparate(GL_FUNC_ADD, eq[e]);
        quad(src);
        /* Now the colour: the destination alpha, as grey. */
        glBlendFunc(GL_DST_ALPHA, GL_ZERO);
        glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
        glRectf(-1.0f, -1.0f, 1.0f, 0.0f);
    }
    glBlendEquation(GL_FUNC_ADD);
    glDisable(GL_BLEND);
}
