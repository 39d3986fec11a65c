/* f06. Fog: GL_LINEAR, GL_EXP and GL_EXP2 on a lit, receding floor (the fog coordinate is the
 * eye-space depth), each with GL_FOG_HINT GL_NICEST and GL_FASTEST, and glFogCoord as the
 * source (GL_FOG_COORD_SRC GL_FOG_COORD, GL 1.4) on a quad whose fog coordinates vary. */
#define NAME "f06_fog"
#define WIDTH 192
#define HEIGHT 128
#include "common.h"

static void setup(void)
{
    GLfloat fog[4] = {0.6f, 0.65f, 0.7f, 1.0f};
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
    glFogfv(GL_FOG_COLOR, fog);
    glFogf(GL_FOG_START, 1.5f);
    glFogf(GL_FOG_END, 9.0f);
    glFogf(GL_FOG_DENSITY, 0.3f);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 0.3f, 1.0f, 0.5f, 0.0f);
}

static void view(int i, int cols, int rows)
{
    int w = WIDTH / cols, h = HEIGHT / rows;
    glViewport((i % cols) * w, (rows - 1 - i / cols) * h, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-0.5, 0.5, -0.5, 0.5, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

static void floor_and_sphere(void)
{
    glEnable(GL_LIGHTING);
    material4(GL_FRONT, GL_DIFFUSE, 0.8f, 0.5f, 0.3f, 1.0f);
    glPushMatrix();
    glTranslatef(0.0f, -1.0f, 0.0f);
    glRotatef(-90.0f, 1.0f, 0.0f, 0.0f);
    glScalef(3.0f, 10.0f, 1.0f);
    glTranslatef(0.0f, 1.0f, 0.0f);
    grid(8);
    glPopMatrix();
    glPushMatrix();
    glTranslatef(0.4f, -0.3f, -4.0f);
    glScalef(0.6f, 0.6f, 0.6f);
    tetra_sphere(3);
    glPopMatrix();
    glDisable(GL_LIGHTING);
}

static void draw(void)
{
    static const GLenum modes[3] = {GL_LINEAR, GL_EXP, GL_EXP2};
    static const GLenum hints[2] = {GL_NICEST, GL_FASTEST};
    glEnable(GL_FOG);
    for (int h = 0; h < 2; h++)
        for (int m = 0; m < 3; m++) {
            view(h * 4 + m, 4, 2);
            glHint(GL_FOG_HINT, hints[h]);
            glFogi(GL_FOG_MODE, modes[m]);
            floor_and_sphere();
        }
    /* Fog coordinates given per vertex. */
    glHint(GL_FOG_HINT, GL_DONT_CARE);
    glFogi(GL_FOG_COORD_SRC, GL_FOG_COORD);
    for (int m = 0; m < 2; m++) {
        cell(3 + 4 * m, 4, 2);
        glFogi(GL_FOG_MODE, modes[m]);
        glBegin(GL_QUADS);
        glColor3f(0.9f, 0.2f, 0.4f);
        glFogCoordf(0.0f);
        glVertex2f(-1.0f, -1.0f);
        glFogCoordf(12.0f);
        glVertex2f(1.0f, -1.0f);
        glFogCoordf(6.0f);
        glVertex2f(1.0f, 1.0f);
        glFogCoordf(2.0f);
        glVertex2f(-1.0f, 1.0f);
        glEnd();
    }
    glFogi(GL_FOG_COORD_SRC, GL_FRAGMENT_DEPTH);
    glDisable(GL_FOG);
}
