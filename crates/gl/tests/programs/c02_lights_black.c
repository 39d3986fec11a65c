/* 2. Lights 1 to 7 enabled with their defaults add nothing: their ambient, diffuse and
 * specular colours are all black. The image equals c01's scene. */
#define NAME "c02_lights_black"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    for (int i = 0; i < 8; i++)
        glEnable(GL_LIGHT0 + i);
    material4(GL_FRONT_AND_BACK, GL_SPECULAR, 0.5f, 0.5f, 0.5f, 1.0f);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 20.0f);
    /* Move lights 1-7 about: with black colours they still add nothing. */
    for (int i = 1; i < 8; i++)
        light4(GL_LIGHT0 + i, GL_POSITION, (float)i - 4.0f, 1.0f, 2.0f, (float)(i % 2));
}

static void draw(void)
{
    glPushMatrix();
    glScalef(0.8f, 0.8f, 0.8f);
    tetra_sphere(4);
    glPopMatrix();
}
