/* Vertex arrays: glDrawArrays with interleaved position, normal and colour (colour material),
 * glDrawElements with unsigned short and unsigned byte indices, and the same mesh from buffer
 * objects. Four cells, each a lit, colour-tracked strip grid. */
#define NAME "vertex_arrays"
#define GL_GLEXT_PROTOTYPES 1
#include "common.h"
#include <GL/glext.h>

#define N 10
struct vert {
    float pos[3];
    float normal[3];
    unsigned char color[4];
};
static struct vert verts[(N + 1) * (N + 1)];
static GLushort strip16[N][2 * (N + 1)];
static GLubyte tris8[6 * 5 * 5];
static GLuint buffers[2];

static void setup(void)
{
    for (int j = 0; j <= N; j++)
        for (int i = 0; i <= N; i++) {
            struct vert *v = &verts[j * (N + 1) + i];
            float x = -1.0f + 2.0f * i / N, y = -1.0f + 2.0f * j / N;
            float z = 0.3f * sinf(3.0f * x) * cosf(2.0f * y);
            v->pos[0] = x;
            v->pos[1] = y;
            v->pos[2] = z;
            float nx = -0.9f * cosf(3.0f * x) * cosf(2.0f * y), ny = 0.6f * sinf(3.0f * x) * sinf(2.0f * y);
            float len = sqrtf(nx * nx + ny * ny + 1.0f);
            v->normal[0] = nx / len;
            v->normal[1] = ny / len;
            v->normal[2] = 1.0f / len;
            v->color[0] = (unsigned char)(255 * i / N);
            v->color[1] = (unsigned char)(255 * j / N);
            v->color[2] = 128;
            v->color[3] = 255;
        }
    for (int j = 0; j < N; j++)
        for (int i = 0; i <= N; i++) {
            strip16[j][2 * i] = (GLushort)((j + 1) * (N + 1) + i);
            strip16[j][2 * i + 1] = (GLushort)(j * (N + 1) + i);
        }
    int k = 0;
    for (int j = 0; j < 5; j++)
        for (int i = 0; i < 5; i++) {
            GLubyte a = (GLubyte)(2 * j * (N + 1) + 2 * i), b = (GLubyte)(a + 2), c = (GLubyte)(a + 2 * (N + 1) + 2), d = (GLubyte)(a + 2 * (N + 1));
            GLubyte t[6] = {a, b, c, a, c, d};
            for (int m = 0; m < 6; m++)
                tris8[k++] = t[m];
        }
    glGenBuffers(2, buffers);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof verts, verts, GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof strip16, strip16, GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);

    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 0.4f, 0.6f, 1.0f, 0.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.4f, 0.4f, 0.4f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 20.0f);
    glEnable(GL_COLOR_MATERIAL);
}

static void pointers(const char *base)
{
    glVertexPointer(3, GL_FLOAT, sizeof(struct vert), base);
    glNormalPointer(GL_FLOAT, sizeof(struct vert), base + 12);
    glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(struct vert), base + 24);
}

static void draw(void)
{
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    cell(0, 2, 2);
    pointers((const char *)verts);
    for (int j = 0; j < N; j++)
        glDrawArrays(GL_POINTS, j * (N + 1), N + 1);
    glDrawArrays(GL_LINE_STRIP, 0, (N + 1) * (N + 1));
    cell(1, 2, 2);
    for (int j = 0; j < N; j++)
        glDrawElements(GL_TRIANGLE_STRIP, 2 * (N + 1), GL_UNSIGNED_SHORT, strip16[j]);
    cell(2, 2, 2);
    glDisableClientState(GL_COLOR_ARRAY);
    glColor3f(0.8f, 0.3f, 0.9f);
    glDrawElements(GL_TRIANGLES, 6 * 5 * 5, GL_UNSIGNED_BYTE, tris8);
    glEnableClientState(GL_COLOR_ARRAY);
    cell(3, 2, 2);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
    pointers((const char *)0);
    for (int j = 0; j < N; j++)
        glDrawElements(GL_TRIANGLE_STRIP, 2 * (N + 1), GL_UNSIGNED_SHORT, (const void *)(sizeof strip16[0] * j));
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_COLOR_ARRAY);
}
