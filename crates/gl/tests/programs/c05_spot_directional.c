/* 5. A spot cone on a directional light (w = 0): the direction from the light to every vertex
 * is the same, so the cone test gives one answer for the whole surface. Light 0 (red) points
 * along -VP and lights everything; light 1 (green) points 60 degrees away with a 30 degree
 * cut-off and lights nothing, not even its ambient term. */
#define NAME "c05_spot_directional"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    light4(GL_LIGHT0, GL_DIFFUSE, 1.0f, 0.2f, 0.2f, 1.0f);
    light4(GL_LIGHT0, GL_AMBIENT, 0.1f, 0.0f, 0.0f, 1.0f);
    light4(GL_LIGHT0, GL_POSITION, 0.0f, 0.5f, 1.0f, 0.0f);
    GLfloat d0[3] = {0.0f, -0.5f, -1.0f};
    glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, d0);
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 20.0f);
    glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 2.0f);
    light4(GL_LIGHT1, GL_DIFFUSE, 0.2f, 1.0f, 0.2f, 1.0f);
    light4(GL_LIGHT1, GL_SPECULAR, 0.2f, 1.0f, 0.2f, 1.0f);
    light4(GL_LIGHT1, GL_AMBIENT, 0.0f, 0.5f, 0.0f, 1.0f);
    light4(GL_LIGHT1, GL_POSITION, 1.0f, 0.0f, 1.0f, 0.0f);
    GLfloat d1[3] = {0.0f, 0.0f, -1.0f};
    glLightfv(GL_LIGHT1, GL_SPOT_DIRECTION, d1);
    glLightf(GL_LIGHT1, GL_SPOT_CUTOFF, 30.0f);
}

static void draw(void)
{
    glScalef(0.85f, 0.85f, 0.85f);
    tetra_sphere(4);
}
