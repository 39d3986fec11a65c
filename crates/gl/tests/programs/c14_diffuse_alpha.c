/* 14. The alpha of a lit colour is the material's diffuse alpha (not a sum of terms); unlit,
 * it is the current colour's. The window has no alpha buffer, so the alphas are read back
 * through feedback mode (GL_3D_COLOR: window x, y, z and RGBA per vertex) and then drawn as
 * grey levels: one bar per vertex, lit (diffuse alpha 0.25), lit with colour material tracking
 * the diffuse colour (alpha 0.6), and unlit (alpha 0.8). The RGB of the lit vertices is drawn
 * beside each bar. */
#define NAME "c14_diffuse_alpha"
#include "common.h"

static GLfloat feedback[256];

static int capture(int lit, int tracked)
{
    glFeedbackBuffer(256, GL_3D_COLOR, feedback);
    glRenderMode(GL_FEEDBACK);
    if (lit)
        glEnable(GL_LIGHTING);
    else
        glDisable(GL_LIGHTING);
    if (tracked) {
        glColorMaterial(GL_FRONT, GL_DIFFUSE);
        glEnable(GL_COLOR_MATERIAL);
    }
    glColor4f(0.3f, 0.9f, 0.5f, tracked ? 0.6f : 0.8f);
    glBegin(GL_TRIANGLES);
    glNormal3f(0.0f, 0.0f, 1.0f);
    glVertex3f(-0.5f, -0.5f, 0.0f);
    glNormal3f(0.0f, 0.6f, 0.8f);
    glVertex3f(0.5f, -0.5f, 0.0f);
    glNormal3f(0.6f, 0.0f, 0.8f);
    glVertex3f(0.0f, 0.5f, 0.0f);
    glEnd();
    glDisable(GL_COLOR_MATERIAL);
    return glRenderMode(GL_RENDER);
}

static void setup(void)
{
    glEnable(GL_LIGHT0);
    material4(GL_FRONT, GL_DIFFUSE, 0.7f, 0.2f, 0.4f, 0.25f);
    material4(GL_FRONT, GL_SPECULAR, 0.5f, 0.5f, 0.5f, 0.9f);
    material4(GL_FRONT, GL_AMBIENT, 0.1f, 0.1f, 0.1f, 0.7f);
    glMaterialf(GL_FRONT, GL_SHININESS, 5.0f);
}

static void draw(void)
{
    glDisable(GL_LIGHTING);
    for (int row = 0; row < 3; row++) {
        int n = capture(row != 2, row == 1);
        glDisable(GL_LIGHTING);
        /* Expect: GL_POLYGON_TOKEN, 3, then 3 vertices of 7 values. */
        if (n != 2 + 3 * 7 || feedback[0] != GL_POLYGON_TOKEN || feedback[1] != 3.0f) {
            glColor3f(1.0f, 0.0f, 0.0f);
            glRectf(-1.0f, 0.35f - 0.7f * row, 1.0f, 0.95f - 0.7f * row);
            continue;
        }
        for (int v = 0; v < 3; v++) {
            const GLfloat *p = feedback + 2 + 7 * v;
            float x0 = -1.0f + 0.66f * v, y0 = 0.35f - 0.7f * row;
            glColor3f(p[6], p[6], p[6]);
            glRectf(x0, y0, x0 + 0.3f, y0 + 0.6f);
            glColor3f(p[3], p[4], p[5]);
            glRectf(x0 + 0.3f, y0, x0 + 0.6f, y0 + 0.6f);
        }
    }
}
