/* 17b. The provoking vertex of line primitives in flat shading, lit: GL_LINES (the second of
 * each pair), GL_LINE_STRIP (the second of each segment), GL_LINE_LOOP (and the first vertex
 * for the closing segment), GL_POINTS. Lighting is on so that each vertex's colour comes from
 * its normal. */
#define NAME "c17_provoking_lines"
#include "common.h"

static void setup(void)
{
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    light4(GL_LIGHT0, GL_DIFFUSE, 1.0f, 0.2f, 0.2f, 1.0f);
    light4(GL_LIGHT0, GL_POSITION, 1.0f, 0.0f, 0.3f, 0.0f);
    light4(GL_LIGHT1, GL_DIFFUSE, 0.2f, 0.3f, 1.0f, 1.0f);
    light4(GL_LIGHT1, GL_POSITION, -1.0f, 0.0f, 0.3f, 0.0f);
    glShadeModel(GL_FLAT);
}

static void star(GLenum mode, int n)
{
    glBegin(mode);
    for (int i = 0; i < n; i++) {
        float a = 6.2831853f * i / n + 0.2f;
        glNormal3f(cosf(a), sinf(a), 0.3f);
        glVertex2f(0.9f * cosf(a * 3.0f), 0.9f * sinf(a * 3.0f));
    }
    glEnd();
}

static void draw(void)
{
    static const GLenum modes[4] = {GL_LINES, GL_LINE_STRIP, GL_LINE_LOOP, GL_POINTS};
    for (int i = 0; i < 4; i++) {
        cell(i, 2, 2);
        star(modes[i], i == 3 ? 40 : 10);
    }
}
