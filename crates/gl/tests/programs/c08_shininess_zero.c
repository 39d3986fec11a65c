/* 8. Shininess 0: (n.h)^0 = 1, so every vertex with n.l > 0 gets the full k_s L_s; shininess
 * 128 beside it for contrast. */
#define NAME "c08_shininess_zero"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, -0.5f, 0.8f, 0.6f, 0.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.5f, 0.1f, 0.1f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.4f, 0.4f, 0.4f, 1.0f);
}

static void draw(void)
{
    for (int side = 0; side < 2; side++) {
        cell(side, 2, 1);
        glMaterialf(GL_FRONT, GL_SHININESS, side == 0 ? 0.0f : 128.0f);
        glScalef(0.95f, 0.95f, 0.95f);
        tetra_sphere(4);
    }
}
