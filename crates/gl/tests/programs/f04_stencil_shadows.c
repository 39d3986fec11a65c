/* f04. The stencil test, shadow-volume style in two passes: a lit floor and an occluder are
 * drawn, then a shadow volume's front faces increment and its back faces decrement the stencil
 * (colour and depth writes off, depth test on); where the count is not 0 a dark quad is
 * blended. A second half exercises every stencil function and operation (with wrap), the masks
 * and glClearStencil. */
#define NAME "f04_stencil_shadows"
#define WIDTH 192
#define HEIGHT 128
#define DISPLAY_MODE (GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH | GLUT_STENCIL)
#include "common.h"

static void box(float x0, float y0, float z0, float x1, float y1, float z1)
{
    float v[8][3] = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                     {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
    static const int f[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
    glBegin(GL_QUADS);
    for (int i = 0; i < 6; i++)
        for (int k = 0; k < 4; k++)
            glVertex3fv(v[f[i][k]]);
    glEnd();
}

static void setup(void)
{
    glClearColor(0.3f, 0.3f, 0.35f, 1.0f);
    glClearStencil(0);
    glEnable(GL_DEPTH_TEST);
}

static void shadows(void)
{
    glViewport(0, 0, 96, 128);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-0.6, 0.6, -0.8, 0.8, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(0.0f, -0.6f, -4.0f);
    glRotatef(30.0f, 1.0f, 0.0f, 0.0f);
    glRotatef(25.0f, 0.0f, 1.0f, 0.0f);
    /* Scene: floor and a block. */
    glColor3f(0.8f, 0.8f, 0.7f);
    glBegin(GL_QUADS);
    glVertex3f(-2.0f, 0.0f, 2.0f);
    glVertex3f(2.0f, 0.0f, 2.0f);
    glVertex3f(2.0f, 0.0f, -2.0f);
    glVertex3f(-2.0f, 0.0f, -2.0f);
    glEnd();
    glColor3f(0.9f, 0.3f, 0.2f);
    box(-0.3f, 0.6f, -0.3f, 0.3f, 0.8f, 0.3f);
    /* Pass 1: the volume below the block, front faces +1, back faces -1. */
    glEnable(GL_STENCIL_TEST);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthMask(GL_FALSE);
    glStencilFunc(GL_ALWAYS, 0, ~0u);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    box(-0.3f, -0.5f, -0.3f, 0.3f, 0.6f, 0.3f);
    glCullFace(GL_FRONT);
    glStencilOp(GL_KEEP, GL_KEEP, GL_DECR);
    box(-0.3f, -0.5f, -0.3f, 0.3f, 0.6f, 0.3f);
    glDisable(GL_CULL_FACE);
    /* Pass 2: darken where the count is not 0. */
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glStencilFunc(GL_NOTEQUAL, 0, ~0u);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glColor4f(0.0f, 0.0f, 0.1f, 0.6f);
    glRectf(-1.0f, -1.0f, 1.0f, 1.0f);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
}

static void functions(void)
{
    static const GLenum funcs[8] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
    static const GLenum ops[8] = {GL_KEEP, GL_ZERO, GL_REPLACE, GL_INCR, GL_DECR, GL_INVERT, GL_INCR_WRAP, GL_DECR_WRAP};
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_STENCIL_TEST);
    for (int i = 0; i < 8; i++) {
        /* Column i: the stencil below is 0 on the left quarter, 1, 2 and 255 on the others. */
        int x = 96 + i * 12, w = 12;
        glMatrixMode(GL_PROJECTION);
        glLoadIdentity();
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();
        glViewport(x, 0, w, 128);
        glStencilMask(0xFF);
        glStencilFunc(GL_ALWAYS, 0, 0xFF);
        glStencilOp(GL_REPLACE, GL_REPLACE, GL_REPLACE);
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        static const int band[4] = {0, 1, 2, 255};
        for (int b = 0; b < 4; b++) {
            glStencilFunc(GL_ALWAYS, band[b], 0xFF);
            glRectf(-1.0f, -1.0f + 0.5f * b, 1.0f, -0.5f + 0.5f * b);
        }
        /* Top half of the column: function i against reference 1 (mask 0xFF) colours green. */
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glStencilFunc(funcs[i], 1, 0xFF);
        glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
        glColor3f(0.2f, 0.9f, 0.3f);
        glRectf(-1.0f, -1.0f, 0.0f, 1.0f);
        /* Right half: operation i on pass (write mask 0x7F, ref 5), then show the result as a
         * grey level through an EQUAL test per value. */
        glStencilFunc(GL_ALWAYS, 5, 0xFF);
        glStencilMask(0x7F);
        glStencilOp(GL_KEEP, GL_KEEP, ops[i]);
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        glRectf(0.0f, -1.0f, 1.0f, 1.0f);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glStencilMask(0xFF);
        glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
        static const int values[10] = {0, 1, 2, 3, 4, 5, 127, 128, 250, 255};
        for (int v = 0; v < 10; v++) {
            glStencilFunc(GL_EQUAL, values[v], 0xFF);
            glColor3f(0.1f * (v + 1), 0.3f, 1.0f - 0.1f * v);
            glRectf(0.0f, -1.0f, 1.0f, 1.0f);
        }
    }
    glDisable(GL_STENCIL_TEST);
    glEnable(GL_DEPTH_TEST);
}

static void draw(void)
{
    glClear(GL_STENCIL_BUFFER_BIT);
    shadows();
    functions();
}
