/* Colour material in the Programming Guide's manner: glColorMaterial(GL_FRONT, GL_DIFFUSE) and
 * a different glColor for each of four spheres; the specular stays the material's. */
#define NAME "colormat"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 1.0f, 1.0f, 1.0f, 0.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.5f, 0.5f, 0.5f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 1.0f, 1.0f, 1.0f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 25.0f);
    glColorMaterial(GL_FRONT, GL_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
}

static void draw(void)
{
    static const float colors[4][3] = {{0.9f, 0.1f, 0.1f}, {0.1f, 0.9f, 0.1f}, {0.1f, 0.2f, 0.9f}, {0.9f, 0.8f, 0.2f}};
    for (int i = 0; i < 4; i++) {
        cell(i, 2, 2);
        glColor3fv(colors[i]);
        glutSolidSphere(0.9, 24, 18);
    }
}
