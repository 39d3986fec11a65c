/* A grid of materials in the Programming Guide's manner: rows of spheres with no, diffuse-only
 * and shiny specular terms, columns adding ambient and emission. */
#define NAME "material_grid"
#define WIDTH 160
#define HEIGHT 120
#include "common.h"

static void setup(void)
{
    glClearColor(0.0f, 0.1f, 0.1f, 1.0f);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_AMBIENT, 0.0f, 0.0f, 0.0f, 1.0f);
    light4(GL_LIGHT0, GL_POSITION, 0.0f, 3.0f, 2.0f, 0.0f);
    GLfloat model_ambient[] = {0.4f, 0.4f, 0.4f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, model_ambient);
}

static void draw(void)
{
    glViewport(0, 0, WIDTH, HEIGHT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(-4.0, 4.0, -3.0, 3.0, -10.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    for (int row = 0; row < 3; row++)
        for (int col = 0; col < 4; col++) {
            glPushMatrix();
            glTranslatef(-3.0f + 2.0f * col, 2.0f - 2.0f * row, 0.0f);
            material4(GL_FRONT, GL_AMBIENT, col >= 1 ? 0.7f : 0.0f, col >= 1 ? 0.7f : 0.0f, col >= 1 ? 0.7f : 0.0f, 1.0f);
            material4(GL_FRONT, GL_DIFFUSE, 0.1f, 0.5f, 0.8f, 1.0f);
            if (row == 0)
                material4(GL_FRONT, GL_SPECULAR, 0.0f, 0.0f, 0.0f, 1.0f);
            else
                material4(GL_FRONT, GL_SPECULAR, 1.0f, 1.0f, 1.0f, 1.0f);
            glMaterialf(GL_FRONT, GL_SHININESS, row == 1 ? 5.0f : 100.0f);
            if (col == 3)
                material4(GL_FRONT, GL_EMISSION, 0.3f, 0.2f, 0.2f, 0.0f);
            else
                material4(GL_FRONT, GL_EMISSION, 0.0f, 0.0f, 0.0f, 1.0f);
            glutSolidSphere(0.9, 20, 16);
            glPopMatrix();
        }
}
