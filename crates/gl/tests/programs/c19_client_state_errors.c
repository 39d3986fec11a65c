/* 19. The client attribute stack and the errors of issue 28: glPopClientAttrib on an empty stack
 * gives GL_STACK_UNDERFLOW and a 17th glPushClientAttrib GL_STACK_OVERFLOW; the vertex array
 * state (pointer size and stride, enable, buffer binding) and the pixel-store state come back at
 * glPopClientAttrib; glScissor with a negative width, glBufferData with a usage that is not one
 * of GL's nine and glDeleteBuffers(-1) are errors that change nothing; glDepthRange(NaN, 2)
 * stores (0, 1). Each check draws a square: green if GL reported the expected error and the
 * state is as expected, red if not (Mesa draws every square green). */
#define NAME "c19_client_state_errors"
#define GL_GLEXT_PROTOTYPES 1
#include <math.h>
#include "common.h"
#include <GL/glext.h>

static int results[24];
static int n_results;

static void expect(GLenum want, int ok)
{
    GLenum got = glGetError();
    results[n_results++] = got == want && ok;
    if (got != want || !ok)
        fprintf(stderr, "check %d: expected 0x%04x, got 0x%04x%s\n", n_results, want, got, ok ? "" : ", wrong state");
    while (glGetError() != GL_NO_ERROR) {
    }
}

static GLint integer(GLenum pname)
{
    GLint v = -7;
    glGetIntegerv(pname, &v);
    return v;
}

static void setup(void)
{
    static const GLfloat a[12], b[12];
    while (glGetError() != GL_NO_ERROR) {
    }
    glPopClientAttrib();
    expect(GL_STACK_UNDERFLOW, integer(GL_CLIENT_ATTRIB_STACK_DEPTH) == 0);

    int max = integer(GL_MAX_CLIENT_ATTRIB_STACK_DEPTH);
    for (int i = 0; i < max; i++)
        glPushClientAttrib(GL_CLIENT_ALL_ATTRIB_BITS);
    expect(GL_NO_ERROR, max >= 16 && integer(GL_CLIENT_ATTRIB_STACK_DEPTH) == max);
    glPushClientAttrib(GL_CLIENT_ALL_ATTRIB_BITS);
    expect(GL_STACK_OVERFLOW, integer(GL_CLIENT_ATTRIB_STACK_DEPTH) == max);
    for (int i = 0; i < max; i++)
        glPopClientAttrib();
    expect(GL_NO_ERROR, integer(GL_CLIENT_ATTRIB_STACK_DEPTH) == 0);

    /* The vertex array group. */
    GLuint buffer = 0;
    glGenBuffers(1, &buffer);
    glVertexPointer(3, GL_FLOAT, 12, a);
    glEnableClientState(GL_VERTEX_ARRAY);
    glPushClientAttrib(GL_CLIENT_VERTEX_ARRAY_BIT);
    glDisableClientState(GL_VERTEX_ARRAY);
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glVertexPointer(2, GL_FLOAT, 8, (const void *)0);
    expect(GL_NO_ERROR, integer(GL_VERTEX_ARRAY_SIZE) == 2 && integer(GL_ARRAY_BUFFER_BINDING) == (GLint)buffer);
    glPopClientAttrib();
    expect(GL_NO_ERROR, integer(GL_VERTEX_ARRAY_SIZE) == 3 && integer(GL_VERTEX_ARRAY_STRIDE) == 12 &&
                            glIsEnabled(GL_VERTEX_ARRAY) && integer(GL_ARRAY_BUFFER_BINDING) == 0);
    glDisableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(4, GL_FLOAT, 0, b);

    /* The pixel-store group; the other group's state is left alone. */
    glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
    glPushClientAttrib(GL_CLIENT_PIXEL_STORE_BIT);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 8);
    glVertexPointer(3, GL_FLOAT, 0, a);
    glPopClientAttrib();
    expect(GL_NO_ERROR, integer(GL_UNPACK_ALIGNMENT) == 2 && integer(GL_VERTEX_ARRAY_SIZE) == 3);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);

    glScissor(0, 0, -1, 4);
    expect(GL_INVALID_VALUE, 1);
    glScissor(0, 0, 4, -1);
    expect(GL_INVALID_VALUE, 1);

    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, 16, NULL, GL_STATIC_DRAW);
    expect(GL_NO_ERROR, 1);
    glBufferData(GL_ARRAY_BUFFER, 32, NULL, GL_STATIC_DRAW + 3); /* 0x88E7: not a usage */
    expect(GL_INVALID_ENUM, 1);
    glBufferData(GL_ARRAY_BUFFER, -1, NULL, GL_STATIC_DRAW);
    expect(GL_INVALID_VALUE, 1);
    glBindBuffer(GL_ARRAY_BUFFER, 0);

    glDeleteBuffers(-1, &buffer);
    expect(GL_INVALID_VALUE, glIsBuffer(buffer));
    glDeleteBuffers(1, &buffer);
    expect(GL_NO_ERROR, !glIsBuffer(buffer));

    glDepthRange(NAN, 2.0);
    GLfloat range[2] = {-7.0f, -7.0f};
    glGetFloatv(GL_DEPTH_RANGE, range);
    expect(GL_NO_ERROR, range[0] == 0.0f && range[1] == 1.0f);
    glDepthRange(0.0, 1.0);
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
}
