/* 3. A directional light (w = 0) ignores k0, k1, k2: left, attenuation (3, 2, 1) on a w = 0
 * light, which must look like no attenuation; right, the same factors on a w = 1 light. */
#define NAME "c03_directional_attenuation"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, 3.0f);
    glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, 2.0f);
    glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, 1.0f);
    light4(GL_LIGHT0, GL_AMBIENT, 0.3f, 0.3f, 0.3f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.6f, 0.6f, 0.6f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 30.0f);
}

static void draw(void)
{
    for (int side = 0; side < 2; side++) {
        cell(side, 2, 1);
        light4(GL_LIGHT0, GL_POSITION, 0.4f, 0.6f, 1.0f, side == 0 ? 0.0f : 1.0f);
        glScalef(0.9f, 0.9f, 0.9f);
        tetra_sphere(4);
    }
}
