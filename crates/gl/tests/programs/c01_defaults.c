/* 1. GL's defaults reproduce GL's image: light 0 white and directional from +z, material
 * 0.2 / 0.8 / 0 / 0, global ambient 0.2, identity matrices. Only lighting and light 0 are
 * switched on (and the depth test). */
#define NAME "c01_defaults"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
}

static void draw(void)
{
    glPushMatrix();
    glTranslatef(-0.45f, 0.3f, 0.0f);
    glScalef(0.5f, 0.5f, 0.5f);
    tetra_sphere(4);
    glPopMatrix();
    glPushMatrix();
    glTranslatef(0.5f, -0.4f, 0.0f);
    glRotatef(50.0f, 1.0f, 0.2f, 0.0f);
    glScalef(0.45f, 0.45f, 0.45f);
    grid(8);
    glPopMatrix();
}
