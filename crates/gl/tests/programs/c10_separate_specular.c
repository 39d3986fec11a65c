/* 10. GL_SEPARATE_SPECULAR_COLOR: the specular sum is clamped on its own and added after the
 * primary colour per fragment (GL 2.1 section 3.9). With a saturated red primary the highlight
 * stays white on the right and turns pink-clamped on the left (single colour). */
#define NAME "c10_separate_specular"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_DIFFUSE, 2.0f, 0.6f, 0.3f, 1.0f);
    light4(GL_LIGHT0, GL_SPECULAR, 0.9f, 0.9f, 0.9f, 1.0f);
    light4(GL_LIGHT0, GL_POSITION, 0.3f, 0.5f, 1.0f, 0.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.9f, 0.4f, 0.2f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.8f, 0.8f, 0.8f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 12.0f);
}

static void draw(void)
{
    for (int side = 0; side < 2; side++) {
        cell(side, 2, 1);
        glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, side ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR);
        glScalef(0.95f, 0.95f, 0.95f);
        tetra_sphere(3);
    }
}
