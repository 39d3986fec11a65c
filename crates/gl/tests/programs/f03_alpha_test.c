/* f03. The alpha test: every comparison function against three reference values, each cell a
 * quad whose alpha runs smoothly from 0 to 1 across it (the colour shows where fragments pass). */
#define NAME "f03_alpha_test"
#define WIDTH 128
#define HEIGHT 96
#include "common.h"

static void setup(void)
{
    glClearColor(0.1f, 0.1f, 0.3f, 1.0f);
}

static void draw(void)
{
    static const GLenum funcs[8] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
    static const float refs[3] = {0.25f, 0.5f, 128.0f / 255.0f};
    glEnable(GL_ALPHA_TEST);
    for (int r = 0; r < 3; r++)
        for (int f = 0; f < 8; f++) {
            cell(r * 8 + f, 8, 3);
            glAlphaFunc(funcs[f], refs[r]);
            glBegin(GL_QUADS);
            glColor4f(1.0f, 0.8f, 0.2f, 0.0f);
            glVertex2f(-1.0f, -1.0f);
            glColor4f(0.2f, 0.9f, 0.4f, 1.0f);
            glVertex2f(1.0f, -1.0f);
            glColor4f(0.2f, 0.9f, 0.4f, 1.0f);
            glVertex2f(1.0f, 1.0f);
            glColor4f(1.0f, 0.8f, 0.2f, 0.0f);
            glVertex2f(-1.0f, 1.0f);
            glEnd();
        }
    glDisable(GL_ALPHA_TEST);
}
