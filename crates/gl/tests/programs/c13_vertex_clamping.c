/* 13. Clamping per vertex before interpolation (GL 2.1 section 2.14.6): a light of intensity 3
 * saturates the vertices near the light; big triangles then interpolate the clamped values,
 * which shows as flattened, straight-edged highlights. */
#define NAME "c13_vertex_clamping"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_DIFFUSE, 3.0f, 1.5f, 0.5f, 1.0f);
    light4(GL_LIGHT0, GL_POSITION, 0.2f, 0.1f, 0.8f, 1.0f);
    glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, 2.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.6f, 0.6f, 0.6f, 1.0f);
}

static void draw(void)
{
    glScalef(1.0f, 1.0f, 1.0f);
    grid(3);
}
