/* f05. The depth test: every comparison function, glDepthMask and glDepthRange. Each cell has a
 * tilted quad at depths across (-0.5, 0.5) drawn first, then a flat quad at z = 0 with the
 * cell's function; the bottom row repeats with the depth range [0.2, 0.7] and the mask off for
 * the flat quad; the same tilted quad drawn again shows which functions accept equal depths. */
#define NAME "f05_depth_funcs"
#define WIDTH 128
#define HEIGHT 64
#include "common.h"

static void setup(void)
{
    glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

static void tilted(void)
{
    glBegin(GL_QUADS);
    glColor3f(0.9f, 0.2f, 0.2f);
    glVertex3f(-1.0f, -1.0f, -0.5f);
    glVertex3f(1.0f, -1.0f, 0.5f);
    glColor3f(0.9f, 0.6f, 0.2f);
    glVertex3f(1.0f, 1.0f, 0.5f);
    glVertex3f(-1.0f, 1.0f, -0.5f);
    glEnd();
}

static void draw(void)
{
    static const GLenum funcs[8] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
    for (int row = 0; row < 2; row++)
        for (int f = 0; f < 8; f++) {
            cell(row * 8 + f, 8, 2);
            if (row == 1)
                glDepthRange(0.2, 0.7);
            glDepthFunc(GL_LESS);
            tilted();
            glDepthFunc(funcs[f]);
            if (row == 1)
                glDepthMask(GL_FALSE);
            glColor3f(0.2f, 0.5f, 0.9f);
            glRectf(-0.8f, -0.8f, 0.8f, 0.2f);
            glDepthMask(GL_TRUE);
            /* Equal depths: the same tilted quad again (the same vertices give the same depths,
             * GL 1.5 Appendix A), green in its upper half where the function accepts equality. */
            glEnable(GL_SCISSOR_TEST);
            int w = WIDTH / 8, h = HEIGHT / 2;
            glScissor(f * w, (1 - row) * h + h / 2, w, h / 2);
            glColor3f(0.2f, 0.9f, 0.3f);
            glBegin(GL_QUADS);
            glVertex3f(-1.0f, -1.0f, -0.5f);
            glVertex3f(1.0f, -1.0f, 0.5f);
            glVertex3f(1.0f, 1.0f, 0.5f);
            glVertex3f(-1.0f, 1.0f, -0.5f);
            glEnd();
            glDisable(GL_SCISSOR_TEST);
            glDepthRange(0.0, 1.0);
        }
    glDepthFunc(GL_LESS);
}
