/* 11. Colour material: the current colour tracks GL_AMBIENT_AND_DIFFUSE (the default mode,
 * top left), GL_DIFFUSE (top right), GL_SPECULAR (bottom left) and GL_EMISSION (bottom right);
 * the colour changes per vertex over a grid. */
#define NAME "c11_color_material"
#include "common.h"

static const GLenum modes[4] = {GL_AMBIENT_AND_DIFFUSE, GL_DIFFUSE, GL_SPECULAR, GL_EMISSION};

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 0.2f, 0.3f, 1.0f, 1.0f);
    light4(GL_LIGHT0, GL_AMBIENT, 0.2f, 0.2f, 0.2f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.3f, 0.3f, 0.3f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 10.0f);
}

static void colored_grid(int n)
{
    glNormal3f(0.0f, 0.0f, 1.0f);
    for (int j = 0; j < n; j++) {
        glBegin(GL_TRIANGLE_STRIP);
        for (int i = 0; i <= n; i++) {
            for (int k = 1; k >= 0; k--) {
                float x = -1.0f + 2.0f * i / n, y = -1.0f + 2.0f * (j + k) / n;
                glColor3f(0.5f + 0.5f * x, 0.5f + 0.5f * y, 0.5f - 0.25f * (x + y));
                glVertex3f(x, y, 0.0f);
            }
        }
        glEnd();
    }
}

static void draw(void)
{
    for (int i = 0; i < 4; i++) {
        cell(i, 2, 2);
        glColorMaterial(GL_FRONT, modes[i]);
        glEnable(GL_COLOR_MATERIAL);
        colored_grid(12);
        glDisable(GL_COLOR_MATERIAL);
        /* Restore what the tracking overwrote, for the next cell. */
        material4(GL_FRONT, GL_AMBIENT, 0.2f, 0.2f, 0.2f, 1.0f);
        material4(GL_FRONT, GL_DIFFUSE, 0.8f, 0.8f, 0.8f, 1.0f);
        material4(GL_FRONT, GL_SPECULAR, 0.3f, 0.3f, 0.3f, 1.0f);
        material4(GL_FRONT, GL_EMISSION, 0.0f, 0.0f, 0.0f, 1.0f);
    }
}
