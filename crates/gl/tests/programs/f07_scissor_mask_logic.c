/* f07. The scissor test (drawing and glClear), the colour mask (drawing and glClear), and every
 * logic op (glLogicOp with GL_COLOR_LOGIC_OP) of a smooth source over a smooth destination. */
#define NAME "f07_scissor_mask_logic"
#define WIDTH 160
#define HEIGHT 128
#include "common.h"

static void setup(void)
{
    glClearColor(0.15f, 0.15f, 0.2f, 1.0f);
}

static void smooth(int flip)
{
    glBegin(GL_QUADS);
    glColor3f(flip ? 0.1f : 0.9f, 0.3f, 0.6f);
    glVertex2f(-1.0f, -1.0f);
    glColor3f(0.7f, flip ? 1.0f : 0.0f, 0.2f);
    glVertex2f(1.0f, -1.0f);
    glColor3f(0.4f, 0.8f, flip ? 0.0f : 1.0f);
    glVertex2f(1.0f, 1.0f);
    glColor3f(0.2f, 0.5f, 0.9f);
    glVertex2f(-1.0f, 1.0f);
    glEnd();
}

static void draw(void)
{
    static const GLenum ops[16] = {GL_CLEAR, GL_AND, GL_AND_REVERSE, GL_COPY, GL_AND_INVERTED, GL_NOOP,
                                   GL_XOR, GL_OR, GL_NOR, GL_EQUIV, GL_INVERT, GL_OR_REVERSE,
                                   GL_COPY_INVERTED, GL_OR_INVERTED, GL_NAND, GL_SET};
    /* Top two rows: the 16 logic ops, 8 a row. */
    for (int i = 0; i < 16; i++) {
        cell(i, 8, 4);
        smooth(0);
        glEnable(GL_COLOR_LOGIC_OP);
        glLogicOp(ops[i]);
        smooth(1);
        glDisable(GL_COLOR_LOGIC_OP);
    }
    /* Third row: colour masks while drawing. */
    for (int i = 0; i < 8; i++) {
        cell(16 + i, 8, 4);
        smooth(0);
        glColorMask(i & 1, (i >> 1) & 1, (i >> 2) & 1, GL_TRUE);
        smooth(1);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    }
    /* Fourth row: the scissor box clips drawing and clearing, also with a colour mask. */
    glViewport(0, 0, WIDTH, 32);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glEnable(GL_SCISSOR_TEST);
    glScissor(5, 3, 37, 22);
    smooth(0);
    glScissor(50, 8, 30, 30);
    glClearColor(0.9f, 0.9f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glScissor(90, 0, 60, 16);
    glColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_TRUE);
    glClearColor(0.5f, 0.9f, 0.9f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glScissor(120, 10, 0, 10);
    smooth(1);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.15f, 0.15f, 0.2f, 1.0f);
}
