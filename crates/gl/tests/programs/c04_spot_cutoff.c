/* 4. Spot cut-off 180 (no cone), 90, 30 with exponent 8, and 0 (nothing, since no vertex lies
 * exactly on the axis) over a finely gridded plane: a positional light 1.2 above the plane,
 * pointing straight down. */
#define NAME "c04_spot_cutoff"
#include "common.h"

static const float cutoffs[4] = {180.0f, 90.0f, 30.0f, 0.0f};

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_AMBIENT, 0.2f, 0.1f, 0.0f, 1.0f);
    glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 0.0f);
}

static void draw(void)
{
    for (int i = 0; i < 4; i++) {
        cell(i, 2, 2);
        /* Light 1.2 in front of the plane, slightly off centre so that no vertex of the 24 x 24
         * grid is exactly on the cone's axis. */
        light4(GL_LIGHT0, GL_POSITION, 0.03f, 0.02f, 1.2f, 1.0f);
        GLfloat dir[3] = {0.0f, 0.0f, -1.0f};
        glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, dir);
        glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, cutoffs[i]);
        glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, i == 2 ? 8.0f : 0.0f);
        grid(24);
    }
}
