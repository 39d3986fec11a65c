/* f08. The per-fragment operations and fog over textured fragments: a modulated RGBA texture
 * (alpha in rings) blended over a smooth background, the alpha test on the texture's alpha,
 * fog after texturing, blending into the alpha buffer, and a stencil mask cut by a textured
 * alpha-tested quad. */
#define NAME "f08_textured_blend"
#define WIDTH 160
#define HEIGHT 128
#define DISPLAY_MODE (GLUT_DOUBLE | GLUT_RGBA | GLUT_ALPHA | GLUT_DEPTH | GLUT_STENCIL)
#include "common.h"
#include "texture.h"

static GLuint tex;

static void setup(void)
{
    static unsigned char img[32 * 32 * 4];
    gradient_rgba(img, 32, 32);
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 32, 32, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    params_2d(GL_LINEAR, GL_LINEAR, GL_REPEAT, GL_REPEAT);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glClearColor(0.1f, 0.2f, 0.3f, 0.4f);
    GLfloat fog[4] = {0.7f, 0.6f, 0.5f, 1.0f};
    glFogfv(GL_FOG_COLOR, fog);
    glFogi(GL_FOG_MODE, GL_LINEAR);
    glFogf(GL_FOG_START, -1.0f);
    glFogf(GL_FOG_END, 3.0f);
}

static void background(void)
{
    static const float c[4][4] = {{0.9f, 0.1f, 0.2f, 0.8f}, {0.1f, 0.9f, 0.3f, 0.2f},
                                  {0.2f, 0.3f, 0.9f, 0.6f}, {0.9f, 0.9f, 0.1f, 1.0f}};
    glDisable(GL_TEXTURE_2D);
    textured_quad(0, 0, 1, 1, c);
    glEnable(GL_TEXTURE_2D);
}

static void draw(void)
{
    static const float white[4][4] = {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}};
    static const float tint[4][4] = {{1.0f, 0.8f, 0.6f, 1.0f}, {0.6f, 1.0f, 0.8f, 0.7f},
                                     {0.8f, 0.6f, 1.0f, 0.5f}, {1.0f, 1.0f, 1.0f, 0.9f}};
    /* 0: blended over the background. */
    cell(0, 4, 2);
    background();
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    textured_quad(0, 0, 2, 2, tint);
    glDisable(GL_BLEND);
    /* 1: the alpha test on the texture's alpha. */
    cell(1, 4, 2);
    background();
    glEnable(GL_ALPHA_TEST);
    glAlphaFunc(GL_GREATER, 0.5f);
    textured_quad(0, 0, 1.5f, 1.5f, white);
    glDisable(GL_ALPHA_TEST);
    /* 2: fog after texturing (fog coordinate from depth, a tilted quad). */
    cell(2, 4, 2);
    glEnable(GL_FOG);
    glBegin(GL_QUADS);
    glColor3f(1, 1, 1);
    glTexCoord2f(0, 0);
    glVertex3f(-1, -1, 1.0f);
    glTexCoord2f(3, 0);
    glVertex3f(1, -1, 1.0f);
    glTexCoord2f(3, 3);
    glVertex3f(1, 1, -2.5f);
    glTexCoord2f(0, 3);
    glVertex3f(-1, 1, -2.5f);
    glEnd();
    glDisable(GL_FOG);
    /* 3: additive blending of two textured quads, then blending reads the alpha buffer. */
    cell(3, 4, 2);
    background();
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    textured_quad(0.25f, 0, 1.25f, 1, tint);
    glBlendFunc(GL_DST_ALPHA, GL_ONE_MINUS_DST_ALPHA);
    textured_quad(0, 0.5f, 1, 1.5f, white);
    glDisable(GL_BLEND);
    /* 4-5: a stencil mask from an alpha-tested textured quad, then a blend through it. */
    glEnable(GL_STENCIL_TEST);
    for (int k = 0; k < 2; k++) {
        cell(4 + k, 4, 2);
        background();
        glStencilFunc(GL_ALWAYS, 1 + k, 0xFF);
        glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        glEnable(GL_ALPHA_TEST);
        glAlphaFunc(k ? GL_LESS : GL_GEQUAL, 0.4f);
        textured_quad(0, 0, 1, 1, white);
        glDisable(GL_ALPHA_TEST);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glStencilFunc(GL_EQUAL, 1 + k, 0xFF);
        glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_COLOR, GL_ONE_MINUS_SRC_COLOR);
        textured_quad(0, 0, 4, 4, tint);
        glDisable(GL_BLEND);
    }
    glDisable(GL_STENCIL_TEST);
    /* 6-7: the alpha buffer's contents, as grey: clear colour alpha, then blended alphas. */
    for (int k = 0; k < 2; k++) {
        cell(6 + k, 4, 2);
        background();
        glEnable(GL_BLEND);
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, k ? GL_ONE : GL_DST_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        textured_quad(0, 0, 1, 1, tint);
        glBlendFunc(GL_DST_ALPHA, GL_ZERO);
        glDisable(GL_TEXTURE_2D);
        glColor4f(1, 1, 1, 1);
        glRectf(-1.0f, -1.0f, 0.0f, 1.0f);
        glEnable(GL_TEXTURE_2D);
        glDisable(GL_BLEND);
    }
    glDisable(GL_TEXTURE_2D);
}
