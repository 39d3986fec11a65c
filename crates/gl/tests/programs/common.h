/*
 * common.h: what illum-gl's conformance programs share. Each program is an ordinary GLUT
 * program (double-buffered RGB window with depth unless DISPLAY_MODE says otherwise, NAME as its
 * title, WIDTH x HEIGHT pixels);
 * it defines setup() (once, after the window exists) and draw() (each frame, after the clear);
 * the display callback clears, draws and swaps. The same source is compiled against Mesa and
 * against illum-gl and the frames are compared pixel by pixel (crates/gl/tests/conformance.rs).
 */
#include <GL/glut.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#ifndef WIDTH
#define WIDTH 128
#endif
#ifndef HEIGHT
#define HEIGHT 128
#endif
/* The window's buffers; programs that need an alpha or a stencil buffer add them. */
#ifndef DISPLAY_MODE
#define DISPLAY_MODE (GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH)
#endif

static void setup(void);
static void draw(void);

static void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    draw();
    glutSwapBuffers();
}

/* Cell `i` of a cols x rows grid of viewports (row 0 at the top), with an orthographic view of
 * [-1.1, 1.1]^2 and depth [-10, 10]; the modelview is reset to the identity. */
static void cell(int i, int cols, int rows)
{
    int w = WIDTH / cols, h = HEIGHT / rows;
    glViewport((i % cols) * w, (rows - 1 - i / cols) * h, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(-1.1, 1.1, -1.1, 1.1, -10.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

/* An n x n grid of quads covering [-1, 1]^2 at z = 0, facing +z. */
static void grid(int n)
{
    glNormal3f(0.0f, 0.0f, 1.0f);
    glBegin(GL_QUADS);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            float x0 = -1.0f + 2.0f * i / n, x1 = -1.0f + 2.0f * (i + 1) / n;
            float y0 = -1.0f + 2.0f * j / n, y1 = -1.0f + 2.0f * (j + 1) / n;
            glVertex3f(x0, y0, 0.0f);
            glVertex3f(x1, y0, 0.0f);
            glVertex3f(x1, y1, 0.0f);
            glVertex3f(x0, y1, 0.0f);
        }
    glEnd();
}

/* The lecture's sphere (6.6): a tetrahedron's faces subdivided `level` times, each new vertex
 * normalised; the normal at a vertex is the vertex. */
static void normalize3(float v[3])
{
    float d = 1.0f / sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] *= d;
    v[1] *= d;
    v[2] *= d;
}

static void sphere_triangle(const float *a, const float *b, const float *c, int level)
{
    if (level == 0) {
        glNormal3fv(a);
        glVertex3fv(a);
        glNormal3fv(b);
        glVertex3fv(b);
        glNormal3fv(c);
        glVertex3fv(c);
        return;
    }
    float ab[3], bc[3], ac[3];
    for (int k = 0; k < 3; k++) {
        ab[k] = (a[k] + b[k]) / 2.0f;
        bc[k] = (b[k] + c[k]) / 2.0f;
        ac[k] = (a[k] + c[k]) / 2.0f;
    }
    normalize3(ab);
    normalize3(bc);
    normalize3(ac);
    sphere_triangle(a, ab, ac, level - 1);
    sphere_triangle(ab, b, bc, level - 1);
    sphere_triangle(c, ac, bc, level - 1);
    sphere_triangle(ab, bc, ac, level - 1);
}

static void tetra_sphere(int level)
{
    float v[4][3] = {
        {0.0f, 0.0f, 1.0f},
        {0.0f, 0.942809f, -0.333333f},
        {-0.816497f, -0.471405f, -0.333333f},
        {0.816497f, -0.471405f, -0.333333f},
    };
    for (int i = 0; i < 4; i++)
        normalize3(v[i]);
    glBegin(GL_TRIANGLES);
    sphere_triangle(v[0], v[1], v[2], level);
    sphere_triangle(v[3], v[2], v[1], level);
    sphere_triangle(v[0], v[3], v[1], level);
    sphere_triangle(v[0], v[2], v[3], level);
    glEnd();
}

static void material4(GLenum face, GLenum pname, float r, float g, float b, float a)
{
    GLfloat v[4] = {r, g, b, a};
    glMaterialfv(face, pname, v);
}

static void light4(GLenum light, GLenum pname, float x, float y, float z, float w)
{
    GLfloat v[4] = {x, y, z, w};
    glLightfv(light, pname, v);
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(DISPLAY_MODE);
    glutInitWindowSize(WIDTH, HEIGHT);
    glutCreateWindow(NAME);
    setup();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
