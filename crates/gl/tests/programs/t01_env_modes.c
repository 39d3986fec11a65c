/* t01. The texture environments of GL 1.5 Tables 3.22-3.23 on an RGBA texture with varying
 * alpha, over quads with a colour per corner: REPLACE, MODULATE, DECAL, BLEND (with an
 * environment colour), ADD, and REPLACE/MODULATE of RGB and ALPHA textures. Nearest filtering
 * of a magnified 8x8 texture, so that every texel is a visible square. */
#define NAME "t01_env_modes"
#define WIDTH 192
#define HEIGHT 128
#include "common.h"
#include "texture.h"

static GLuint tex[3];

static void setup(void)
{
    unsigned char rgba[8 * 8 * 4], rgb[8 * 8 * 3], alpha[8 * 8];
    const unsigned char a[3] = {250, 200, 20}, b[3] = {30, 90, 220};
    checker_rgba(rgba, 8, 2, a, b);
    for (int i = 0; i < 64; i++) {
        rgb[3 * i] = rgba[4 * i];
        rgb[3 * i + 1] = rgba[4 * i + 1];
        rgb[3 * i + 2] = rgba[4 * i + 2];
        alpha[i] = rgba[4 * i + 3];
    }
    glGenTextures(3, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    params_2d(GL_NEAREST, GL_NEAREST, GL_REPEAT, GL_REPEAT);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 8, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    glBindTexture(GL_TEXTURE_2D, tex[1]);
    params_2d(GL_NEAREST, GL_NEAREST, GL_REPEAT, GL_REPEAT);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 8, 8, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
    glBindTexture(GL_TEXTURE_2D, tex[2]);
    params_2d(GL_NEAREST, GL_NEAREST, GL_REPEAT, GL_REPEAT);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA, 8, 8, 0, GL_ALPHA, GL_UNSIGNED_BYTE, alpha);
    glEnable(GL_TEXTURE_2D);
    const float env[4] = {0.1f, 0.8f, 0.4f, 0.6f};
    glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, env);
}

static void draw(void)
{
    const float colors[4][4] = {{1, 0.2f, 0.2f, 1}, {0.2f, 1, 0.2f, 0.5f}, {0.2f, 0.2f, 1, 0.25f}, {1, 1, 1, 0.75f}};
    const GLint modes[6] = {GL_REPLACE, GL_MODULATE, GL_DECAL, GL_BLEND, GL_ADD, GL_MODULATE};
    for (int i = 0; i < 12; i++) {
        cell(i, 6, 2);
        int t = i < 6 ? 0 : (i < 9 ? 1 : 2);
        glBindTexture(GL_TEXTURE_2D, tex[t]);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, modes[i % 6]);
        glRotatef(10.0f * (i % 3), 0, 0, 1);
        glScalef(0.75f, 0.75f, 1.0f); /* inside the view: a clipped draw splits quads the other way in llvmpipe */
        textured_quad(0, 0, 1, 1, colors);
    }
}
