/* 7. No specular where n.l <= 0: a light from behind and to the side, shininess 0 (so any
 * specular would be the full k_s), and a viewer in front. Only the lit crescent shows the
 * specular term; the rest of the sphere keeps ambient only. */
#define NAME "c07_no_specular_backlit"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 1.0f, 0.3f, -0.6f, 0.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.2f, 0.4f, 0.8f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.7f, 0.5f, 0.0f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 0.0f);
}

static void draw(void)
{
    glScalef(0.85f, 0.85f, 0.85f);
    tetra_sphere(4);
}
