/* 16. A light's position is transformed by the modelview current when glLight(GL_POSITION) is
 * called, and stays where it was put when the modelview changes afterwards. Left: the light is
 * set in eye space, then the sphere is rotated; right: the light is set after the rotation,
 * so it turns with the sphere. */
#define NAME "c16_light_captured"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    material4(GL_FRONT, GL_DIFFUSE, 0.8f, 0.7f, 0.2f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.6f, 0.6f, 0.6f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 30.0f);
    GLfloat dir[3] = {0.0f, 0.0f, -1.0f};
    glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, dir);
}

static void draw(void)
{
    for (int side = 0; side < 2; side++) {
        cell(side, 2, 1);
        if (side == 0)
            light4(GL_LIGHT0, GL_POSITION, 0.0f, 0.0f, 2.0f, 1.0f);
        glRotatef(75.0f, 0.0f, 1.0f, 0.0f);
        glRotatef(20.0f, 1.0f, 0.0f, 0.0f);
        if (side == 1)
            light4(GL_LIGHT0, GL_POSITION, 0.0f, 0.0f, 2.0f, 1.0f);
        glScalef(0.9f, 0.9f, 0.9f);
        tetra_sphere(4);
    }
}
