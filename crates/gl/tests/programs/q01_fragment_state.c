/* q01. glGet of the state and limits of GL 1.5 chapters 3.8-4.1 (texturing, fog, the
 * per-fragment operations), printed after setting each group to non-default values: the
 * output on illum must equal Mesa's line for line (crates/gl/tests/conformance.rs,
 * state_queries_match_mesa). Window-dependent values (bits of the visual) are printed too. */
#define GL_GLEXT_PROTOTYPES
#include <GL/glut.h>
#include <GL/glext.h>
#include <stdio.h>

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

static void getb(const char *name, GLenum e, int n)
{
    GLboolean v[16] = {0};
    glGetBooleanv(e, v);
    printf("%s:", name);
    for (int i = 0; i < n; i++)
        printf(" %d", v[i]);
    printf("\n");
}

#define I(e, n) geti(#e, e, n)
#define F(e, n) getf(#e, e, n)
#define B(e, n) getb(#e, e, n)
#define E(e) printf("%s: %d\n", #e, glIsEnabled(e))

static void dump(void)
{
    E(GL_FOG); I(GL_FOG_MODE, 1); F(GL_FOG_DENSITY, 1); F(GL_FOG_START, 1); F(GL_FOG_END, 1);
    F(GL_FOG_COLOR, 4); F(GL_FOG_INDEX, 1); I(GL_FOG_COORD_SRC, 1); I(GL_FOG_HINT, 1);
    E(GL_SCISSOR_TEST); I(GL_SCISSOR_BOX, 4);
    E(GL_ALPHA_TEST); I(GL_ALPHA_TEST_FUNC, 1); F(GL_ALPHA_TEST_REF, 1);
    E(GL_STENCIL_TEST); I(GL_STENCIL_FUNC, 1); I(GL_STENCIL_VALUE_MASK, 1); I(GL_STENCIL_REF, 1);
    I(GL_STENCIL_FAIL, 1); I(GL_STENCIL_PASS_DEPTH_FAIL, 1); I(GL_STENCIL_PASS_DEPTH_PASS, 1);
    I(GL_STENCIL_WRITEMASK, 1); I(GL_STENCIL_CLEAR_VALUE, 1);
    E(GL_DEPTH_TEST); I(GL_DEPTH_FUNC, 1); B(GL_DEPTH_WRITEMASK, 1); F(GL_DEPTH_RANGE, 2); F(GL_DEPTH_CLEAR_VALUE, 1);
    E(GL_BLEND); I(GL_BLEND_SRC, 1); I(GL_BLEND_DST, 1); I(GL_BLEND_SRC_RGB, 1); I(GL_BLEND_DST_RGB, 1);
    I(GL_BLEND_SRC_ALPHA, 1); I(GL_BLEND_DST_ALPHA, 1); I(GL_BLEND_EQUATION, 1);
    I(GL_BLEND_EQUATION_RGB, 1); I(GL_BLEND_EQUATION_ALPHA, 1); F(GL_BLEND_COLOR, 4);
    E(GL_DITHER); E(GL_COLOR_LOGIC_OP); E(GL_INDEX_LOGIC_OP); I(GL_LOGIC_OP_MODE, 1);
    B(GL_COLOR_WRITEMASK, 4); F(GL_COLOR_CLEAR_VALUE, 4); F(GL_ACCUM_CLEAR_VALUE, 4);
    I(GL_RED_BITS, 1); I(GL_GREEN_BITS, 1); I(GL_BLUE_BITS, 1); I(GL_ALPHA_BITS, 1);
    I(GL_DEPTH_BITS, 1); I(GL_STENCIL_BITS, 1);
    I(GL_PERSPECTIVE_CORRECTION_HINT, 1); I(GL_POINT_SMOOTH_HINT, 1); I(GL_LINE_SMOOTH_HINT, 1);
    I(GL_POLYGON_SMOOTH_HINT, 1);
    E(GL_COLOR_SUM); F(GL_CURRENT_SECONDARY_COLOR, 4); F(GL_CURRENT_FOG_COORD, 1);
    I(GL_LIGHT_MODEL_COLOR_CONTROL, 1);
    printf("error: 0x%x\n", glGetError());
}

static void display(void)
{
    printf("-- defaults\n");
    dump();
    glEnable(GL_FOG);
    glFogi(GL_FOG_MODE, GL_EXP2);
    glFogf(GL_FOG_DENSITY, 0.25f);
    glFogf(GL_FOG_START, -2.0f);
    glFogf(GL_FOG_END, 7.5f);
    GLfloat fc[4] = {0.1f, 0.2f, 0.3f, 0.4f};
    glFogfv(GL_FOG_COLOR, fc);
    glFogi(GL_FOG_COORD_SRC, GL_FOG_COORD);
    glHint(GL_FOG_HINT, GL_NICEST);
    glEnable(GL_SCISSOR_TEST);
    glScissor(3, 4, 50, 60);
    glEnable(GL_ALPHA_TEST);
    glAlphaFunc(GL_GEQUAL, 0.3f);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_NOTEQUAL, 7, 0x3C);
    glStencilOp(GL_INCR_WRAP, GL_DECR, GL_INVERT);
    glStencilMask(0x55);
    glClearStencil(9);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GEQUAL);
    glDepthMask(GL_FALSE);
    glDepthRange(0.25, 0.75);
    glClearDepth(0.5);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_DST_COLOR, GL_CONSTANT_ALPHA, GL_ZERO);
    glBlendEquationSeparate(GL_FUNC_REVERSE_SUBTRACT, GL_MAX);
    glBlendColor(0.5f, 0.25f, 0.125f, 1.0f);
    glDisable(GL_DITHER);
    glEnable(GL_COLOR_LOGIC_OP);
    glLogicOp(GL_NAND);
    glColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_FALSE);
    glClearColor(0.5f, 0.6f, 0.7f, 0.8f);
    glClearAccum(0.1f, 0.2f, 0.3f, 0.4f);
    glHint(GL_PERSPECTIVE_CORRECTION_HINT, GL_FASTEST);
    glEnable(GL_COLOR_SUM);
    glSecondaryColor3f(0.3f, 0.6f, 0.9f);
    glFogCoordf(2.5f);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);
    printf("-- set\n");
    dump();
    /* Errors: each bad value gives the specification's error. */
    glBlendFunc(0x1234, GL_ONE); printf("bad blend factor: 0x%x\n", glGetError());
    glBlendEquation(GL_ONE); printf("bad blend equation: 0x%x\n", glGetError());
    glStencilOp(GL_KEEP, 0x1234, GL_KEEP); printf("bad stencil op: 0x%x\n", glGetError());
    glStencilFunc(0x1234, 0, 0); printf("bad stencil func: 0x%x\n", glGetError());
    glAlphaFunc(GL_ONE, 0.0f); printf("bad alpha func: 0x%x\n", glGetError());
    glDepthFunc(GL_ONE); printf("bad depth func: 0x%x\n", glGetError());
    glLogicOp(GL_ONE); printf("bad logic op: 0x%x\n", glGetError());
    glFogi(GL_FOG_MODE, GL_ONE); printf("bad fog mode: 0x%x\n", glGetError());
    glFogf(GL_FOG_DENSITY, -1.0f); printf("negative fog density: 0x%x\n", glGetError());
    glScissor(0, 0, -1, 1); printf("negative scissor: 0x%x\n", glGetError());
    glHint(GL_FOG_HINT, GL_ONE); printf("bad hint: 0x%x\n", glGetError());
    glBegin(GL_TRIANGLES); glBlendFunc(GL_ONE, GL_ONE); glEnd(); printf("inside begin: 0x%x\n", glGetError());
    glStencilMask(0x1FF);
    glStencilFunc(GL_LESS, 300, 0x3FF);
    I(GL_STENCIL_WRITEMASK, 1); I(GL_STENCIL_VALUE_MASK, 1); I(GL_STENCIL_REF, 1);
    glStencilFunc(GL_LESS, -5, 0x3FF);
    I(GL_STENCIL_REF, 1);
    printf("-- after errors\n");
    dump();
    fflush(stdout);
    exit(0);
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_ALPHA | GLUT_DEPTH | GLUT_STENCIL);
    glutInitWindowSize(64, 64);
    glutCreateWindow("q01_fragment_state");
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
