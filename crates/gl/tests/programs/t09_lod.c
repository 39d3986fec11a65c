/* t09. The level of detail and mipmap levels (GL 1.5 §3.8.8-3.8.10): every cell draws the
 * same tilted, receding quad, so that λ runs over several levels from bottom to top.
 *  - row 0: GL_GENERATE_MIPMAP (GL 1.4) derives the levels of a 32x32 gradient checker,
 *    then a glTexSubImage2D of the base level derives them again; with each mipmap filter.
 *  - row 1: a texture whose explicit levels have distinct colours, with GL_TEXTURE_MIN_LOD,
 *    GL_TEXTURE_MAX_LOD, GL_TEXTURE_BASE_LEVEL and GL_TEXTURE_MAX_LEVEL limiting the levels.
 *  - row 2: the same texture with GL_TEXTURE_LOD_BIAS of the texture object, of the unit's
 *    environment (GL_TEXTURE_FILTER_CONTROL) and of both.
 *  - row 3: texture borders: border = 1 images under GL_CLAMP, GL_CLAMP_TO_BORDER and
 *    GL_CLAMP_TO_EDGE, magnified. Mesa strips borders (mesa_deviations.c, check 4) and samples
 *    the border colour instead, so the border texels here equal GL_TEXTURE_BORDER_COLOR: the
 *    frames agree while illum takes its border path. */
#define NAME "t09_lod"
#define WIDTH 240
#define HEIGHT 192
#include "common.h"
#include "texture.h"

static GLuint tex[4];

static void level_image(unsigned char *img, int n, const unsigned char c[3])
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            unsigned char *p = img + 4 * (j * n + i);
            int light = ((i + j) % 2) ? 255 : 190;
            for (int k = 0; k < 3; k++)
                p[k] = (unsigned char)(c[k] * light / 255);
            p[3] = 255;
        }
}

static void setup(void)
{
    static unsigned char img[64 * 64 * 4], sub[8 * 8 * 4];
    const unsigned char a[3] = {250, 220, 40}, b[3] = {30, 60, 200};
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glGenTextures(4, tex);
    /* Generated mipmaps. */
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    glTexParameteri(GL_TEXTURE_2D, GL_GENERATE_MIPMAP, GL_TRUE);
    checker_rgba(img, 32, 3, a, b);
    for (int t = 0; t < 32 * 32; t++)
        img[4 * t + 1] = (unsigned char)(img[4 * t + 1] / 2 + 4 * (t % 32));
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 32, 32, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    for (int t = 0; t < 64; t++) {
        sub[4 * t] = 255;
        sub[4 * t + 1] = (unsigned char)(t * 4);
        sub[4 * t + 2] = 0;
        sub[4 * t + 3] = 255;
    }
    glTexSubImage2D(GL_TEXTURE_2D, 0, 4, 20, 8, 8, GL_RGBA, GL_UNSIGNED_BYTE, sub);
    /* Explicit levels of distinct colours. */
    static const unsigned char colors[7][3] = {
        {255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}, {255, 0, 255}, {0, 255, 255}, {255, 255, 255}};
    glBindTexture(GL_TEXTURE_2D, tex[1]);
    for (int l = 0, n = 64; n >= 1; l++, n /= 2) {
        level_image(img, n, colors[l]);
        glTexImage2D(GL_TEXTURE_2D, l, GL_RGBA, n, n, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    }
    /* A 6x6 image with a border (4x4 inside) and a 10x4 one (8x2 inside), both with border
     * texels of the border colour. */
    const float border[4] = {1.0f, 0.5f, 0.0f, 1.0f};
    const unsigned char bc[4] = {255, 128, 0, 255};
    for (int t = 0; t < 2; t++) {
        int w = t ? 10 : 6, h = t ? 4 : 6;
        for (int j = 0; j < h; j++)
            for (int i = 0; i < w; i++) {
                unsigned char *p = img + 4 * (j * w + i);
                int edge = i == 0 || j == 0 || i == w - 1 || j == h - 1;
                p[0] = edge ? bc[0] : (unsigned char)(40 * i);
                p[1] = edge ? bc[1] : (unsigned char)(60 * j);
                p[2] = edge ? bc[2] : (unsigned char)(t ? 250 : 120);
                p[3] = 255;
            }
        glBindTexture(GL_TEXTURE_2D, tex[2 + t]);
        glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 1, GL_RGBA, GL_UNSIGNED_BYTE, img);
    }
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
}

/* A quad receding from the viewer, inside the view volume (a draw that Mesa clips takes
 * another path, whose rounding of the clipped vertices would show at texel edges). */
static void receding_quad(void)
{
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-0.5, 0.5, -0.5, 0.5, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glTranslatef(0.0f, 0.6f, -3.2f);
    glRotatef(-62.0f, 1, 0, 0);
    glRotatef(4.0f, 0, 0, 1);
    glScalef(0.5f, 2.0f, 1.0f);
    textured_quad(0.0f, 0.0f, 2.0f, 6.0f, NULL);
}

static void draw(void)
{
    const GLint mins[5] = {GL_NEAREST_MIPMAP_NEAREST, GL_LINEAR_MIPMAP_NEAREST, GL_NEAREST_MIPMAP_LINEAR,
                           GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR};
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    for (int i = 0; i < 5; i++) {
        cell(i, 5, 4);
        params_2d(mins[i], GL_LINEAR, GL_REPEAT, GL_REPEAT);
        receding_quad();
    }
    /* MIN_LOD, MAX_LOD, BASE_LEVEL, MAX_LEVEL. */
    glBindTexture(GL_TEXTURE_2D, tex[1]);
    for (int i = 0; i < 5; i++) {
        cell(5 + i, 5, 4);
        params_2d(i % 2 ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST_MIPMAP_LINEAR, GL_LINEAR, GL_REPEAT, GL_REPEAT);
        glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MIN_LOD, i == 0 || i == 4 ? 1.5f : -1000.0f);
        glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_LOD, i == 1 || i == 4 ? 2.25f : 1000.0f);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, i == 2 ? 2 : (i == 4 ? 1 : 0));
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, i == 3 ? 2 : (i == 4 ? 4 : 1000));
        receding_quad();
    }
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MIN_LOD, -1000.0f);
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_LOD, 1000.0f);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 1000);
    /* LOD bias of the texture, of the environment, of both. */
    const float tex_bias[5] = {1.5f, -1.0f, 0.0f, 0.0f, 0.75f};
    const float env_bias[5] = {0.0f, 0.0f, 2.0f, -0.5f, 0.75f};
    for (int i = 0; i < 5; i++) {
        cell(10 + i, 5, 4);
        params_2d(i % 2 ? GL_NEAREST_MIPMAP_LINEAR : GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, GL_REPEAT, GL_REPEAT);
        glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_LOD_BIAS, tex_bias[i]);
        glTexEnvf(GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS, env_bias[i]);
        receding_quad();
    }
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_LOD_BIAS, 0.0f);
    glTexEnvf(GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS, 0.0f);
    /* Borders under GL_CLAMP, GL_LINEAR, magnified. */
    for (int i = 0; i < 5; i++) {
        cell(15 + i, 5, 4);
        glBindTexture(GL_TEXTURE_2D, tex[2 + i % 2]);
        GLint wrap = i < 2 ? GL_CLAMP : (i < 4 ? GL_CLAMP_TO_BORDER : GL_CLAMP_TO_EDGE);
        params_2d(GL_LINEAR, i == 4 ? GL_NEAREST : GL_LINEAR, wrap, wrap);
        glRotatef(9.0f * i, 0, 0, 1);
        glScalef(0.75f, 0.75f, 1.0f);
        textured_quad(-0.3f, -0.3f, 1.3f, 1.3f, NULL);
    }
}
