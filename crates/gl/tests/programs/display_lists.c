/* Display lists: a list holding materials, matrices and a sphere; a list calling it three
 * times (nested); GL_COMPILE_AND_EXECUTE; glCallLists with a list base; a list compiled from
 * glDrawArrays (the arrays are read when the list is compiled, then changed); and a deleted
 * list, which draws nothing. */
#define NAME "display_lists"
#include "common.h"

static GLuint base;
static float tri[9] = {-0.8f, -0.8f, 0.0f, 0.8f, -0.8f, 0.0f, 0.0f, 0.8f, 0.0f};

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    base = glGenLists(6);
    glNewList(base, GL_COMPILE);
    material4(GL_FRONT, GL_DIFFUSE, 0.9f, 0.4f, 0.1f, 1.0f);
    glPushMatrix();
    glScalef(0.3f, 0.3f, 0.3f);
    tetra_sphere(2);
    glPopMatrix();
    glEndList();
    glNewList(base + 1, GL_COMPILE);
    for (int i = 0; i < 3; i++) {
        glPushMatrix();
        glTranslatef(-0.6f + 0.6f * i, 0.0f, 0.0f);
        glCallList(base);
        glPopMatrix();
    }
    glEndList();
    glNewList(base + 2, GL_COMPILE_AND_EXECUTE);
    material4(GL_FRONT, GL_DIFFUSE, 0.2f, 0.5f, 0.9f, 1.0f);
    glEndList();
    glNewList(base + 3, GL_COMPILE);
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, tri);
    glNormal3f(0.0f, 0.0f, 1.0f);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDisableClientState(GL_VERTEX_ARRAY);
    glEndList();
    tri[7] = -0.2f; /* the list keeps the triangle as it was */
    glNewList(base + 4, GL_COMPILE);
    glRectf(-0.5f, -0.5f, 0.5f, 0.5f);
    glEndList();
    glDeleteLists(base + 4, 1);
}

static void draw(void)
{
    cell(0, 2, 2);
    glCallList(base + 1);
    cell(1, 2, 2);
    glCallList(base + 3);
    cell(2, 2, 2);
    GLubyte names[2] = {0, 2};
    glListBase(base);
    glTranslatef(0.0f, 0.4f, 0.0f);
    glCallLists(2, GL_UNSIGNED_BYTE, names);
    glTranslatef(0.0f, -0.8f, 0.0f);
    glCallList(base);
    cell(3, 2, 2);
    glCallList(base + 4);
    glCallList(base + 5);
    glutSolidSphere(glIsList(base + 4) ? 0.9 : 0.4, 12, 8);
}
