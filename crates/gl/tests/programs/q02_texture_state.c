/* q02. glGet of texturing's limits and state (GL 1.5 §3.8, §2.10.4, §6.1.3-6.1.4, Tables
 * 6.16-6.22 and 6.26), printed at the defaults and after setting each group to non-default
 * values, with the errors of bad calls: the output on illum must equal Mesa's line for line
 * (crates/gl/tests/conformance.rs, state_queries_match_mesa). */
#define GL_GLEXT_PROTOTYPES
#include <GL/glut.h>
#include <GL/glext.h>
#include <stdio.h>
#include <stdlib.h>

static void geti(const char *name, GLenum e, int n)
{
    GLint v[16] = {0};
    glGetIntegerv(e, v);
    printf("%s:", name);
    for (int i = 0; i < n; i++)
        printf(" %d", v[i]);
    printf("\n");
}

static void getf(const char *name, GLenum e, int n)
{
    GLfloat v[16] = {0};
    glGetFloatv(e, v);
    printf("%s:", name);
    for (int i = 0; i < n; i++)
        printf(" %.4f", v[i]);
    printf("\n");
}

#define I(e, n) geti(#e, e, n)
#define F(e, n) getf(#e, e, n)
#define E(e) printf("%s: %d\n", #e, glIsEnabled(e))
#define ERR(what) printf("%s: 0x%x\n", what, glGetError())

static void tex_params(const char *target_name, GLenum target)
{
    const GLenum ints[] = {GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER, GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T,
                           GL_TEXTURE_WRAP_R, GL_TEXTURE_BASE_LEVEL, GL_TEXTURE_MAX_LEVEL, GL_GENERATE_MIPMAP,
                           GL_DEPTH_TEXTURE_MODE, GL_TEXTURE_COMPARE_MODE, GL_TEXTURE_COMPARE_FUNC,
                           GL_TEXTURE_RESIDENT};
    const GLenum floats[] = {GL_TEXTURE_MIN_LOD, GL_TEXTURE_MAX_LOD, GL_TEXTURE_LOD_BIAS, GL_TEXTURE_PRIORITY};
    printf("%s params:", target_name);
    for (unsigned k = 0; k < sizeof ints / sizeof ints[0]; k++) {
        GLint v = -1;
        glGetTexParameteriv(target, ints[k], &v);
        printf(" %d", v);
    }
    for (unsigned k = 0; k < sizeof floats / sizeof floats[0]; k++) {
        GLfloat v = -1;
        glGetTexParameterfv(target, floats[k], &v);
        printf(" %.4f", v);
    }
    GLfloat bc[4] = {-1, -1, -1, -1};
    glGetTexParameterfv(target, GL_TEXTURE_BORDER_COLOR, bc);
    printf(" border %.4f %.4f %.4f %.4f\n", bc[0], bc[1], bc[2], bc[3]);
}

static void level_params(const char *name, GLenum target, int level)
{
    const GLenum pnames[] = {GL_TEXTURE_WIDTH, GL_TEXTURE_HEIGHT, GL_TEXTURE_DEPTH, GL_TEXTURE_BORDER,
                             GL_TEXTURE_INTERNAL_FORMAT, GL_TEXTURE_RED_SIZE, GL_TEXTURE_GREEN_SIZE,
                             GL_TEXTURE_BLUE_SIZE, GL_TEXTURE_ALPHA_SIZE, GL_TEXTURE_LUMINANCE_SIZE,
                             GL_TEXTURE_INTENSITY_SIZE, GL_TEXTURE_DEPTH_SIZE, GL_TEXTURE_COMPRESSED};
    printf("%s level %d:", name, level);
    GLint width = -1;
    glGetTexLevelParameteriv(target, level, GL_TEXTURE_WIDTH, &width);
    for (unsigned k = 0; k < sizeof pnames / sizeof pnames[0]; k++) {
        GLint v = -1;
        glGetTexLevelParameteriv(target, level, pnames[k], &v);
        /* Of a missing image GL 1.5 (Table 6.17) says internal format 1, Mesa GL_RGBA (as
         * later GLs): not compared. */
        if (pnames[k] == GL_TEXTURE_INTERNAL_FORMAT && width == 0)
            printf(" -");
        else
            printf(" %d", v);
    }
    printf("\n");
}

static void env(void)
{
    const GLenum pnames[] = {GL_TEXTURE_ENV_MODE, GL_COMBINE_RGB, GL_COMBINE_ALPHA, GL_SOURCE0_RGB, GL_SOURCE1_RGB,
                             GL_SOURCE2_RGB, GL_SOURCE0_ALPHA, GL_SOURCE1_ALPHA, GL_SOURCE2_ALPHA,
                             GL_OPERAND0_RGB, GL_OPERAND1_RGB, GL_OPERAND2_RGB, GL_OPERAND0_ALPHA,
                             GL_OPERAND1_ALPHA, GL_OPERAND2_ALPHA};
    printf("env:");
    for (unsigned k = 0; k < sizeof pnames / sizeof pnames[0]; k++) {
        GLint v = -1;
        glGetTexEnviv(GL_TEXTURE_ENV, pnames[k], &v);
        printf(" 0x%x", v);
    }
    GLfloat c[4], s[2], b;
    glGetTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, c);
    glGetTexEnvfv(GL_TEXTURE_ENV, GL_RGB_SCALE, &s[0]);
    glGetTexEnvfv(GL_TEXTURE_ENV, GL_ALPHA_SCALE, &s[1]);
    glGetTexEnvfv(GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS, &b);
    printf(" color %.4f %.4f %.4f %.4f scale %.1f %.1f bias %.4f\n", c[0], c[1], c[2], c[3], s[0], s[1], b);
}

static void gen(void)
{
    const GLenum coords[4] = {GL_S, GL_T, GL_R, GL_Q};
    for (int k = 0; k < 4; k++) {
        GLint mode = -1;
        GLfloat o[4], e[4];
        glGetTexGeniv(coords[k], GL_TEXTURE_GEN_MODE, &mode);
        glGetTexGenfv(coords[k], GL_OBJECT_PLANE, o);
        glGetTexGenfv(coords[k], GL_EYE_PLANE, e);
        printf("texgen %d: 0x%x object %.4f %.4f %.4f %.4f eye %.4f %.4f %.4f %.4f\n", k, mode, o[0], o[1], o[2],
               o[3], e[0], e[1], e[2], e[3]);
    }
}

static void unit_state(void)
{
    I(GL_ACTIVE_TEXTURE, 1); I(GL_CLIENT_ACTIVE_TEXTURE, 1);
    I(GL_TEXTURE_BINDING_1D, 1); I(GL_TEXTURE_BINDING_2D, 1); I(GL_TEXTURE_BINDING_3D, 1);
    I(GL_TEXTURE_BINDING_CUBE_MAP, 1);
    E(GL_TEXTURE_1D); E(GL_TEXTURE_2D); E(GL_TEXTURE_3D); E(GL_TEXTURE_CUBE_MAP);
    E(GL_TEXTURE_GEN_S); E(GL_TEXTURE_GEN_T); E(GL_TEXTURE_GEN_R); E(GL_TEXTURE_GEN_Q);
    F(GL_TEXTURE_MATRIX, 16); I(GL_TEXTURE_STACK_DEPTH, 1); F(GL_CURRENT_TEXTURE_COORDS, 4);
    env();
    gen();
    tex_params("2d", GL_TEXTURE_2D);
    tex_params("3d", GL_TEXTURE_3D);
    tex_params("cube", GL_TEXTURE_CUBE_MAP);
    printf("error: 0x%x\n", glGetError());
}

static void display(void)
{
    printf("-- limits\n");
    /* The limits illum shares with Mesa are printed; the others (Mesa's are larger: sizes
     * 16384, 2048 and 16384, 8 units, 12 compressed formats) only against GL's minimums. */
    F(GL_MAX_TEXTURE_LOD_BIAS, 1); I(GL_MAX_TEXTURE_STACK_DEPTH, 1);
    GLint lim[5];
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &lim[0]);
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &lim[1]);
    glGetIntegerv(GL_MAX_CUBE_MAP_TEXTURE_SIZE, &lim[2]);
    glGetIntegerv(GL_MAX_TEXTURE_UNITS, &lim[3]);
    glGetIntegerv(GL_NUM_COMPRESSED_TEXTURE_FORMATS, &lim[4]);
    printf("at least GL's minimums: %d %d %d %d %d\n", lim[0] >= 64, lim[1] >= 16, lim[2] >= 16, lim[3] >= 2,
           lim[4] >= 0);
    printf("-- defaults\n");
    unit_state();
    level_params("2d default", GL_TEXTURE_2D, 0);

    printf("-- set\n");
    GLuint names[4];
    glGenTextures(4, names);
    printf("names: %u %u %u %u\n", names[0], names[1], names[2], names[3]);
    printf("is before bind: %d\n", glIsTexture(names[0]));
    glActiveTexture(GL_TEXTURE2);
    glClientActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, names[0]);
    glBindTexture(GL_TEXTURE_3D, names[1]);
    glBindTexture(GL_TEXTURE_CUBE_MAP, names[2]);
    printf("is after bind: %d %d\n", glIsTexture(names[0]), glIsTexture(names[3]));
    glEnable(GL_TEXTURE_2D);
    glEnable(GL_TEXTURE_CUBE_MAP);
    glEnable(GL_TEXTURE_GEN_S);
    glEnable(GL_TEXTURE_GEN_Q);
    static unsigned char img[8 * 4 * 4];
    for (int i = 0; i < 8 * 4 * 4; i++)
        img[i] = (unsigned char)(i * 13);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 8, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glTexImage2D(GL_TEXTURE_2D, 1, GL_RGB5, 4, 2, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glTexImage2D(GL_TEXTURE_2D, 2, GL_LUMINANCE8_ALPHA8, 2, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glTexImage2D(GL_TEXTURE_2D, 3, GL_INTENSITY, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RGB, 4, 2, 2, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glTexImage2D(GL_TEXTURE_CUBE_MAP_NEGATIVE_Y, 0, GL_ALPHA, 2, 2, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_MIRRORED_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 1);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 3);
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MIN_LOD, -2.5f);
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_LOD, 7.25f);
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_LOD_BIAS, 0.75f);
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_PRIORITY, 0.5f);
    glTexParameteri(GL_TEXTURE_2D, GL_GENERATE_MIPMAP, GL_TRUE);
    glTexParameteri(GL_TEXTURE_2D, GL_DEPTH_TEXTURE_MODE, GL_INTENSITY);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_R_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_GREATER);
    const GLfloat border[4] = {0.25f, -0.5f, 1.5f, 0.75f};
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_DOT3_RGBA);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_SUBTRACT);
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_RGB, GL_TEXTURE3);
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE2_ALPHA, GL_PRIMARY_COLOR);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_ONE_MINUS_SRC_ALPHA);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, 2.0f);
    glTexEnvf(GL_TEXTURE_ENV, GL_ALPHA_SCALE, 4.0f);
    const GLfloat ec[4] = {0.1f, 1.2f, -0.3f, 0.4f};
    glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, ec);
    glTexEnvf(GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS, -1.5f);
    glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_SPHERE_MAP);
    glTexGeni(GL_R, GL_TEXTURE_GEN_MODE, GL_REFLECTION_MAP);
    glTexGeni(GL_Q, GL_TEXTURE_GEN_MODE, GL_EYE_LINEAR);
    const GLfloat plane[4] = {1.0f, 2.0f, 3.0f, 4.0f};
    glTexGenfv(GL_T, GL_OBJECT_PLANE, plane);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(1.0f, 0.0f, 0.0f);
    glScalef(2.0f, 2.0f, 2.0f);
    glTexGenfv(GL_Q, GL_EYE_PLANE, plane);
    glLoadIdentity();
    glMatrixMode(GL_TEXTURE);
    glPushMatrix();
    glRotatef(30.0f, 0, 0, 1);
    glTranslatef(0.5f, 0.25f, 0.0f);
    glMatrixMode(GL_MODELVIEW);
    glMultiTexCoord4f(GL_TEXTURE2, 0.5f, 0.25f, -1.0f, 2.0f);
    unit_state();
    level_params("2d", GL_TEXTURE_2D, 0);
    level_params("2d", GL_TEXTURE_2D, 1);
    level_params("2d", GL_TEXTURE_2D, 2);
    level_params("2d", GL_TEXTURE_2D, 3);
    level_params("2d", GL_TEXTURE_2D, 4);
    level_params("3d", GL_TEXTURE_3D, 0);
    level_params("cube -y", GL_TEXTURE_CUBE_MAP_NEGATIVE_Y, 0);
    level_params("cube +x", GL_TEXTURE_CUBE_MAP_POSITIVE_X, 0);
    printf("error: 0x%x\n", glGetError());
    GLboolean resident[2] = {7, 7};
    GLuint two[2] = {names[0], names[1]};
    printf("resident: %d\n", glAreTexturesResident(2, two, resident));
    ERR("resident error");

    printf("-- other units\n");
    glActiveTexture(GL_TEXTURE0);
    I(GL_TEXTURE_BINDING_2D, 1); I(GL_TEXTURE_STACK_DEPTH, 1); E(GL_TEXTURE_2D);
    glActiveTexture(GL_TEXTURE2);

    printf("-- proxies\n");
    glTexImage2D(GL_PROXY_TEXTURE_2D, 0, GL_RGBA8, 64, 32, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
    level_params("proxy 64x32", GL_PROXY_TEXTURE_2D, 0);
    glTexImage2D(GL_PROXY_TEXTURE_2D, 0, GL_RGBA8, 1 << 20, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
    level_params("proxy too wide", GL_PROXY_TEXTURE_2D, 0);
    ERR("proxy too wide error");
    glTexImage3D(GL_PROXY_TEXTURE_3D, 0, GL_LUMINANCE, 16, 16, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
    level_params("proxy 3d", GL_PROXY_TEXTURE_3D, 0);
    glTexImage3D(GL_PROXY_TEXTURE_3D, 0, GL_RGBA8, 1 << 14, 1 << 14, 1 << 14, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
    level_params("proxy 3d too big", GL_PROXY_TEXTURE_3D, 0);
    glTexImage2D(GL_PROXY_TEXTURE_CUBE_MAP, 0, GL_RGB, 16, 16, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
    level_params("proxy cube", GL_PROXY_TEXTURE_CUBE_MAP, 0);
    ERR("proxy error");

    printf("-- get tex image\n");
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    unsigned char out[8 * 4 * 4 + 8];
    /* (Level 1 is GL_RGB5: read as bytes, Mesa widens 5 bits by replicating them, illum by
     * rounding x * 255 / 31; GL leaves the rounding open, so it is not read here.) */
    GLenum formats[4] = {GL_RGBA, GL_RGB, GL_LUMINANCE, GL_BGRA};
    for (int k = 0; k < 4; k++) {
        for (unsigned i = 0; i < sizeof out; i++)
            out[i] = 0xEE;
        glGetTexImage(GL_TEXTURE_2D, 0, formats[k], GL_UNSIGNED_BYTE, out);
        printf("level 0 as 0x%x:", formats[k]);
        for (int i = 0; i < 8 * 4 * 4 + 2; i++)
            printf(" %d", out[i]);
        printf(" (0x%x)\n", glGetError());
    }
    for (unsigned i = 0; i < sizeof out; i++)
        out[i] = 0xEE;
    glGetTexImage(GL_TEXTURE_2D, 2, GL_LUMINANCE_ALPHA, GL_UNSIGNED_BYTE, out);
    printf("level 2 as LA: %d %d %d %d %d (0x%x)\n", out[0], out[1], out[2], out[3], out[4], glGetError());
    GLushort s565[3] = {0xEEEE, 0xEEEE, 0xEEEE};
    glGetTexImage(GL_TEXTURE_2D, 3, GL_RGB, GL_UNSIGNED_SHORT_5_6_5, s565);
    printf("level 3 as 565: 0x%x 0x%x (0x%x)\n", s565[0], s565[1], glGetError());

    printf("-- errors\n");
    glBindTexture(GL_TEXTURE_3D, names[0]); ERR("bind 2d name to 3d");
    glBindTexture(0x1234, names[3]); ERR("bind bad target");
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_REPEAT); ERR("bad min filter");
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST_MIPMAP_NEAREST); ERR("bad mag filter");
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_NEAREST); ERR("bad wrap");
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, -1); ERR("negative base level");
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, -1); ERR("negative max level");
    glTexParameteri(GL_TEXTURE_2D, 0x1234, 0); ERR("bad parameter");
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_ONE); ERR("bad compare func");
    glTexParameteri(GL_TEXTURE_2D, GL_DEPTH_TEXTURE_MODE, GL_RGB); ERR("bad depth mode");
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_ONE); ERR("bad env mode");
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_DOT3_RGB); ERR("dot3 for alpha");
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_COLOR); ERR("colour operand for alpha");
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_RGB, GL_TEXTURE31); ERR("source of a missing unit");
    glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, 3.0f); ERR("rgb scale 3");
    glTexEnvi(0x1234, GL_TEXTURE_ENV_MODE, GL_REPLACE); ERR("bad env target");
    glTexGeni(GL_Q, GL_TEXTURE_GEN_MODE, GL_SPHERE_MAP); ERR("sphere map for q");
    glTexGeni(GL_R, GL_TEXTURE_GEN_MODE, GL_NORMAL_MAP); ERR("normal map for r");
    glTexGeni(0x1234, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR); ERR("bad coordinate");
    /* Mesa takes units up to its many combined image units, illum up to its 4: an enumerant
     * below GL_TEXTURE0 is no unit on either. */
    glActiveTexture(GL_TEXTURE0 - 1); ERR("active unit -1");
    glClientActiveTexture(GL_TEXTURE0 - 1); ERR("client active unit -1");
    glTexImage2D(GL_TEXTURE_2D, -1, GL_RGBA, 4, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, img); ERR("negative level");
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 4, 4, 2, GL_RGBA, GL_UNSIGNED_BYTE, img); ERR("border 2");
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, -4, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, img); ERR("negative width");
    glTexImage2D(GL_TEXTURE_2D, 0, 0x1234, 4, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, img); ERR("bad internal format");
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 4, 4, 0, 0x1234, GL_UNSIGNED_BYTE, img); ERR("bad format");
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 4, 4, 0, GL_RGBA, 0x1234, img); ERR("bad type");
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 4, 4, 0, GL_RGB, GL_UNSIGNED_SHORT_4_4_4_4, img); ERR("4444 as rgb");
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 4, 4, 0, GL_DEPTH_COMPONENT, GL_FLOAT, img); ERR("depth data, rgba");
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT, 4, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, img); ERR("rgba data, depth");
    glTexImage2D(GL_TEXTURE_1D, 0, GL_RGBA, 4, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, img); ERR("2d call for 1d");
    glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X, 0, GL_RGBA, 4, 2, 0, GL_RGBA, GL_UNSIGNED_BYTE, img); ERR("cube face not square");
    glTexSubImage2D(GL_TEXTURE_2D, 1, 2, 0, 4, 2, GL_RGBA, GL_UNSIGNED_BYTE, img); ERR("sub image outside");
    glTexSubImage2D(GL_TEXTURE_2D, 5, 0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, img); ERR("sub image of no level");
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 6, 0, 0, 0, 4, 4); ERR("copy sub image outside");
    glGetTexImage(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT, GL_FLOAT, out); ERR("get depth of rgba");
    glGetTexLevelParameteriv(GL_TEXTURE_CUBE_MAP, 0, GL_TEXTURE_WIDTH, (GLint *)out); ERR("level parameter of cube");
    glGetTexLevelParameteriv(GL_TEXTURE_2D, -1, GL_TEXTURE_WIDTH, (GLint *)out); ERR("level parameter level -1");
    glGetTexParameteriv(GL_TEXTURE_2D, 0x1234, (GLint *)out); ERR("bad get parameter");
    glGetTexEnviv(GL_TEXTURE_ENV, 0x1234, (GLint *)out); ERR("bad get env");
    glPixelStorei(GL_UNPACK_ALIGNMENT, 3); ERR("alignment 3");
    glPixelStorei(GL_UNPACK_ROW_LENGTH, -1); ERR("negative row length");
    glBegin(GL_TRIANGLES); glBindTexture(GL_TEXTURE_2D, 0); glEnd(); ERR("bind inside begin");
    GLint m = -1;
    glMatrixMode(GL_TEXTURE);
    for (int k = 0; k < 12; k++)
        glPushMatrix();
    ERR("texture stack overflow");
    glGetIntegerv(GL_TEXTURE_STACK_DEPTH, &m);
    printf("stack depth: %d\n", m);
    for (int k = 0; k < 12; k++)
        glPopMatrix();
    ERR("texture stack underflow");
    glMatrixMode(GL_MODELVIEW);
    glDeleteTextures(1, &names[1]);
    printf("deleted: is %d, 3d binding ", glIsTexture(names[1]));
    I(GL_TEXTURE_BINDING_3D, 1);
    printf("-- after errors\n");
    unit_state();
    fflush(stdout);
    exit(0);
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(64, 64);
    glutCreateWindow("q02_texture_state");
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
