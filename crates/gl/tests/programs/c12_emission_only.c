/* 12. Emission with no light enabled: c = e_cm + a_cm * a_cs, one flat colour whatever the
 * normals, (0.04, 0.34, 0.34) with the defaults and emission (0, 0.3, 0.3). */
#define NAME "c12_emission_only"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    material4(GL_FRONT_AND_BACK, GL_EMISSION, 0.0f, 0.3f, 0.3f, 1.0f);
    GLfloat ambient[4] = {0.2f, 0.3f, 0.1f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
}

static void draw(void)
{
    glScalef(0.9f, 0.9f, 0.9f);
    tetra_sphere(3);
}
