/* 18. Out-of-range values are rejected with GL_INVALID_VALUE and change nothing: spot exponent
 * 129, cut-off 91 and -1, negative attenuation, shininess 129; a bad enumerant gives
 * GL_INVALID_ENUM; glBegin inside glBegin and glEnd without glBegin give GL_INVALID_OPERATION.
 * Each check draws a square: green if GL reported the expected error and the state is as
 * before, red if not. The last row lights a sphere with the state after all the bad calls,
 * which must equal the state before them. */
#define NAME "c18_range_errors"
#include "common.h"

static int results[16];
static int n_results;

static void expect(GLenum want, int unchanged)
{
    GLenum got = glGetError();
    results[n_results++] = got == want && unchanged;
    if (got != want)
        fprintf(stderr, "check %d: expected 0x%04x, got 0x%04x\n", n_results, want, got);
    while (glGetError() != GL_NO_ERROR) {
    }
}

static float light_param(GLenum pname)
{
    GLfloat v[4] = {-7.0f, -7.0f, -7.0f, -7.0f};
    glGetLightfv(GL_LIGHT0, pname, v);
    return v[0];
}

static void setup(void)
{
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_DEPTH_TEST);
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 45.0f);
    glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 2.0f);
    light4(GL_LIGHT0, GL_POSITION, 0.0f, 0.0f, 3.0f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.5f, 0.5f, 0.5f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 10.0f);
    while (glGetError() != GL_NO_ERROR) {
    }

    glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 129.0f);
    expect(GL_INVALID_VALUE, light_param(GL_SPOT_EXPONENT) == 2.0f);
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 91.0f);
    expect(GL_INVALID_VALUE, light_param(GL_SPOT_CUTOFF) == 45.0f);
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, -1.0f);
    expect(GL_INVALID_VALUE, light_param(GL_SPOT_CUTOFF) == 45.0f);
    glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, -0.5f);
    expect(GL_INVALID_VALUE, light_param(GL_LINEAR_ATTENUATION) == 0.0f);
    glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, -1.0f);
    expect(GL_INVALID_VALUE, light_param(GL_CONSTANT_ATTENUATION) == 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 129.0f);
    GLfloat s = -1.0f;
    glGetMaterialfv(GL_FRONT, GL_SHININESS, &s);
    expect(GL_INVALID_VALUE, s == 10.0f);
    glLightf(GL_LIGHT0 + 8, GL_SPOT_EXPONENT, 1.0f);
    expect(GL_INVALID_ENUM, 1);
    glShadeModel(GL_LINE);
    GLint model = 0;
    glGetIntegerv(GL_SHADE_MODEL, &model);
    expect(GL_INVALID_ENUM, model == GL_SMOOTH);
    glEnd();
    expect(GL_INVALID_OPERATION, 1);
    glBegin(GL_TRIANGLES);
    glBegin(GL_TRIANGLES);
    glEnd();
    expect(GL_INVALID_OPERATION, 1);
    glMaterialf(GL_FRONT, GL_SHININESS, 128.0f);
    expect(GL_NO_ERROR, 1);
    glMaterialf(GL_FRONT, GL_SHININESS, 10.0f);
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 180.0f);
    expect(GL_NO_ERROR, light_param(GL_SPOT_CUTOFF) == 180.0f);
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 45.0f);
}

static void draw(void)
{
    cell(0, 1, 1);
    glDisable(GL_LIGHTING);
    for (int i = 0; i < n_results; i++) {
        float x = -1.0f + 0.33f * (i % 6), y = 0.7f - 0.33f * (i / 6);
        glColor3f(results[i] ? 0.0f : 1.0f, results[i] ? 0.8f : 0.0f, 0.0f);
        glRectf(x + 0.03f, y + 0.03f, x + 0.3f, y + 0.3f);
    }
    glEnable(GL_LIGHTING);
    glTranslatef(0.0f, -0.55f, 0.0f);
    glScalef(0.45f, 0.45f, 0.45f);
    tetra_sphere(3);
}
