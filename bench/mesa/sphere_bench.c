/*
 * sphere_bench.c: the shading lecture's sphere (6.6, recursive subdivision of a tetrahedron)
 * drawn with OpenGL 1.x fixed-function lighting on Mesa, to time Mesa's software rasterizers
 * (llvmpipe, softpipe) and to write reference frames that illum's GL model is compared with.
 *
 * One frame is glClear + draw + glFinish. The program prints one machine-readable line per run
 * (`mesa key=value ...`) and, with --out, writes the last frame as a binary PPM (P6).
 * The scene is described in bench/README.md; keep the two in step.
 *
 * Two window-system back ends, chosen at compile time:
 *   default      freeglut window (double-buffered, drawing to the back buffer), needs an X
 *                server such as Xvfb;
 *   -DUSE_OSMESA off-screen Mesa (gallium OSMesa, the same llvmpipe/softpipe), no X server.
 *
 * Build: see bench/mesa/Makefile. Run `sphere_bench --help` for the options.
 */
#define _POSIX_C_SOURCE 200809L
#define GL_GLEXT_PROTOTYPES 1

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef USE_OSMESA
#include <GL/osmesa.h>
#else
#include <GL/freeglut.h>
#endif
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glu.h>

#define MAX_LEVEL 10
#define FILL_QUADS 16

enum path { PATH_ARRAYS, PATH_VBO, PATH_LIST, PATH_IMMEDIATE, PATH_FILL, PATH_BLEND, PATH_BILINEAR, PATH_TRILINEAR };
static const char *const path_names[] = {"arrays", "vbo", "list", "immediate", "fill", "blend", "bilinear", "trilinear"};
#define LAST_PATH PATH_TRILINEAR
#define FILL_PATH(p) ((p) >= PATH_FILL)

struct options {
    enum path path;
    int lights;       /* 1 or 8 */
    int flat;         /* GL_FLAT instead of GL_SMOOTH */
    int positional;   /* lights at w = 1 instead of w = 0 */
    int level;        /* subdivision level: 4 * 4^level triangles */
    int width, height;
    int frames, warmup;
    int swap;         /* GLUT only: also swap buffers each frame (adds the copy to the X server) */
    const char *out;  /* PPM file for the frame drawn after the timed ones */
};

/* ---------------------------------------------------------------- the sphere (lecture 6.6) */

struct mesh {
    float *pos;    /* 3 floats per vertex, 3 vertices per triangle, no sharing */
    float *nrm;    /* the unit normal of a vertex is the vertex itself */
    size_t n_vertices, cap;
};

/* Normalise in single precision with the same operations as glam's Vec3::normalize
 * (x*x + y*y + z*z, sqrt, reciprocal, multiply), so that these vertices equal
 * illum_core::shapes::tetra_sphere's bit for bit; compile with -ffp-contract=off. */
static void normalize3(float v[3])
{
    float d = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    float r = 1.0f / sqrtf(d);
    v[0] *= r;
    v[1] *= r;
    v[2] *= r;
}

static void emit(struct mesh *m, const float v[3])
{
    memcpy(m->pos + 3 * m->n_vertices, v, 3 * sizeof(float));
    memcpy(m->nrm + 3 * m->n_vertices, v, 3 * sizeof(float));
    m->n_vertices++;
}

static void midpoint(const float a[3], const float b[3], float out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = (a[i] + b[i]) / 2.0f;
    normalize3(out);
}

/* The lecture's triangle(a, b, c, level), counting the remaining levels down to zero. */
static void triangle(struct mesh *m, const float a[3], const float b[3], const float c[3], int level)
{
    if (level == 0) {
        emit(m, a);
        emit(m, b);
        emit(m, c);
        return;
    }
    float ab[3], bc[3], ac[3];
    midpoint(a, b, ab);
    midpoint(b, c, bc);
    midpoint(a, c, ac);
    triangle(m, a, ab, ac, level - 1);
    triangle(m, ab, b, bc, level - 1);
    triangle(m, c, ac, bc, level - 1);
    triangle(m, ab, bc, ac, level - 1);
}

static int build_sphere(struct mesh *m, int level)
{
    /* sphere.c's tetrahedron, normalised first as illum-core does (a change of ~1e-6). */
    float v[4][3] = {
        {0.0f, 0.0f, 1.0f},
        {0.0f, 0.942809f, -0.333333f},
        {-0.816497f, -0.471405f, -0.333333f},
        {0.816497f, -0.471405f, -0.333333f},
    };
    for (int i = 0; i < 4; i++)
        normalize3(v[i]);
    size_t n_triangles = (size_t)4 << (2 * level);
    m->cap = 3 * n_triangles;
    m->n_vertices = 0;
    m->pos = malloc(m->cap * 3 * sizeof(float));
    m->nrm = malloc(m->cap * 3 * sizeof(float));
    if (!m->pos || !m->nrm)
        return -1;
    triangle(m, v[0], v[1], v[2], level);
    triangle(m, v[3], v[2], v[1], level);
    triangle(m, v[0], v[3], v[1], level);
    triangle(m, v[0], v[2], v[3], level);
    return m->n_vertices == m->cap ? 0 : -1;
}

/* ---------------------------------------------------------------- the scene (bench/README.md) */

/* Light directions (w = 0) or positions (w = 1, --positional) in world coordinates. Light 0 is
 * the reference frame's light; lights 1-7 are added for the 8-light benchmark. */
static const GLfloat light_xyz[8][3] = {
    {1.0f, 1.0f, 1.0f},  {-1.0f, 1.0f, 1.0f}, {1.0f, -1.0f, 1.0f}, {-1.0f, -1.0f, 1.0f},
    {0.0f, 0.0f, 1.0f},  {1.0f, 0.0f, 0.5f},  {-1.0f, 0.0f, 0.5f}, {0.0f, 1.0f, 0.5f},
};

static void setup_lit_scene(const struct options *o)
{
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(45.0, (double)o->width / (double)o->height, 1.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);

    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_NORMALIZE);
    glShadeModel(o->flat ? GL_FLAT : GL_SMOOTH);

    const GLfloat global_ambient[4] = {0.2f, 0.2f, 0.2f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, global_ambient);
    glEnable(GL_LIGHTING);

    const GLfloat black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    const GLfloat white[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    const GLfloat grey[4] = {0.25f, 0.25f, 0.25f, 1.0f};
    for (int i = 0; i < o->lights; i++) {
        GLenum light = GL_LIGHT0 + (GLenum)i;
        /* Set while the modelview holds the view, so positions are in world coordinates. */
        GLfloat p[4] = {light_xyz[i][0], light_xyz[i][1], light_xyz[i][2], o->positional ? 1.0f : 0.0f};
        glLightfv(light, GL_POSITION, p);
        glLightfv(light, GL_AMBIENT, black);
        glLightfv(light, GL_DIFFUSE, i == 0 ? white : grey);
        glLightfv(light, GL_SPECULAR, i == 0 ? white : grey);
        glEnable(light);
    }

    const GLfloat k_a[4] = {0.2f, 0.05f, 0.05f, 1.0f};
    const GLfloat k_d[4] = {0.8f, 0.2f, 0.2f, 1.0f};
    const GLfloat k_s[4] = {0.6f, 0.6f, 0.6f, 1.0f};
    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, k_a);
    glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, k_d);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, k_s);
    glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, black);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40.0f);
}

/* Fill-bound scene: 16 unlit full-screen quads, each nearer than the last, so every fragment
 * passes the depth test and is written. The depth test stays on on purpose: without it
 * llvmpipe may drop the earlier quads of a tile that a later opaque quad covers whole. */
static void setup_fill_scene(void)
{
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
    glShadeModel(GL_SMOOTH);
}

/* The fill variants: "blend" blends each quad over the last (alpha 0.5, SRC_ALPHA,
 * ONE_MINUS_SRC_ALPHA); "bilinear" and "trilinear" modulate each quad by a 256x256 RGBA texture
 * repeated (GL_LINEAR magnified 4 x 3 times, or GL_LINEAR_MIPMAP_LINEAR over its box-filtered
 * mipmaps minified 16 x 9 times). */
static void setup_fill_variant(enum path path)
{
    if (path == PATH_BLEND) {
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        return;
    }
    if (path != PATH_BILINEAR && path != PATH_TRILINEAR)
        return;
    enum { N = 256 };
    static unsigned char texels[N * N * 4];
    for (int y = 0; y < N; y++)
        for (int x = 0; x < N; x++) {
            unsigned char *t = texels + 4 * (y * N + x);
            int check = ((x >> 5) ^ (y >> 5)) & 1;
            t[0] = (unsigned char)(check ? 255 : x);
            t[1] = (unsigned char)(check ? y : 255 - y);
            t[2] = (unsigned char)((x * y) >> 8);
            t[3] = 255;
        }
    GLuint tex;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    if (path == PATH_TRILINEAR) {
        /* Every level down to 1x1, each the 2x2 box average of the one above. */
        static unsigned char next[N / 2 * N / 2 * 4];
        unsigned char *src = texels;
        for (int level = 0, n = N; n >= 1; level++, n /= 2) {
            glTexImage2D(GL_TEXTURE_2D, level, GL_RGBA, n, n, 0, GL_RGBA, GL_UNSIGNED_BYTE, src);
            int m = n / 2;
            for (int y = 0; y < m; y++)
                for (int x = 0; x < m; x++)
                    for (int c = 0; c < 4; c++) {
                        int sum = src[4 * (2 * y * n + 2 * x) + c] + src[4 * (2 * y * n + 2 * x + 1) + c] +
                                  src[4 * ((2 * y + 1) * n + 2 * x) + c] + src[4 * ((2 * y + 1) * n + 2 * x + 1) + c];
                        next[4 * (y * m + x) + c] = (unsigned char)((sum + 2) / 4);
                    }
            memcpy(texels, next, (size_t)m * m * 4);
            src = texels;
        }
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    } else {
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, N, N, 0, GL_RGBA, GL_UNSIGNED_BYTE, texels);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    }
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glEnable(GL_TEXTURE_2D);
}

static void draw_fill(enum path path)
{
    /* Texture repeats: 16 x 9 for trilinear (each texel smaller than a pixel at 1920x1080),
     * 4 x 3 for bilinear (magnified). */
    float rs = path == PATH_TRILINEAR ? 16.0f : 4.0f, rt = path == PATH_TRILINEAR ? 9.0f : 3.0f;
    float a = path == PATH_BLEND ? 0.5f : 1.0f;
    glBegin(GL_QUADS);
    for (int k = 0; k < FILL_QUADS; k++) {
        float z = 0.9f - 0.1f * (float)k;
        float t = (float)k / (float)(FILL_QUADS - 1);
        float o = 0.01f * (float)k;
        glColor4f(t, 0.2f, 1.0f - t, a);
        glTexCoord2f(o, o);
        glVertex3f(-1.0f, -1.0f, z);
        glColor4f(1.0f - t, t, 0.2f, a);
        glTexCoord2f(rs + o, o);
        glVertex3f(1.0f, -1.0f, z);
        glColor4f(0.2f, 1.0f - t, t, a);
        glTexCoord2f(rs + o, rt + o);
        glVertex3f(1.0f, 1.0f, z);
        glColor4f(t, t, t, a);
        glTexCoord2f(o, rt + o);
        glVertex3f(-1.0f, 1.0f, z);
    }
    glEnd();
}

static void draw_immediate(const struct mesh *m)
{
    glBegin(GL_TRIANGLES);
    for (size_t i = 0; i < m->n_vertices; i++) {
        glNormal3fv(m->nrm + 3 * i);
        glVertex3fv(m->pos + 3 * i);
    }
    glEnd();
}

/* ---------------------------------------------------------------- timing and output */

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* CPU time of the whole process, llvmpipe's rasterizer threads included: on a shared machine
 * cpu_seconds / seconds shows how much of the cores the run actually got. */
static double cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int write_ppm(const char *file, int w, int h)
{
    unsigned char *rgb = malloc((size_t)w * (size_t)h * 3);
    if (!rgb)
        return -1;
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb);
    FILE *f = fopen(file, "wb");
    if (!f) {
        fprintf(stderr, "sphere_bench: cannot write %s: %s\n", file, strerror(errno));
        free(rgb);
        return -1;
    }
    fprintf(f, "P6\n%d %d\n255\n", w, h);
    /* GL's rows run bottom to top, PPM's top to bottom. */
    for (int y = h - 1; y >= 0; y--)
        fwrite(rgb + (size_t)y * (size_t)w * 3, 1, (size_t)w * 3, f);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        fprintf(stderr, "sphere_bench: error writing %s\n", file);
        free(rgb);
        return -1;
    }
    free(rgb);
    return 0;
}

static void present(const struct options *o)
{
#ifdef USE_OSMESA
    (void)o;
#else
    if (o->swap)
        glutSwapBuffers();
#endif
}

static int run(const struct options *o, const char *backend)
{
    const char *renderer = (const char *)glGetString(GL_RENDERER);
    const char *version = (const char *)glGetString(GL_VERSION);
    const char *vendor = (const char *)glGetString(GL_VENDOR);
    GLint viewport[4] = {0, 0, 0, 0}, depth_bits = 0;
    glGetIntegerv(GL_VIEWPORT, viewport);
    glGetIntegerv(GL_DEPTH_BITS, &depth_bits);
    const char *threads = getenv("LP_NUM_THREADS");
    printf("mesa-info backend=%s gl_renderer=\"%s\" gl_vendor=\"%s\" gl_version=\"%s\" depth_bits=%d "
           "lp_num_threads=%s\n",
           backend, renderer ? renderer : "?", vendor ? vendor : "?", version ? version : "?", depth_bits,
           threads ? threads : "default");
    if (viewport[2] != o->width || viewport[3] != o->height) {
        fprintf(stderr, "sphere_bench: drawable is %dx%d, asked for %dx%d (is the X screen large enough?)\n",
                viewport[2], viewport[3], o->width, o->height);
        return 1;
    }
    /* The short name for the result line: "llvmpipe (LLVM 15.0.6, 256 bits)" -> "llvmpipe". */
    char short_renderer[64] = "?";
    if (renderer) {
        size_t n = strcspn(renderer, " ");
        if (n >= sizeof short_renderer)
            n = sizeof short_renderer - 1;
        memcpy(short_renderer, renderer, n);
        short_renderer[n] = '\0';
    }

    struct mesh m = {0};
    GLuint list = 0, vbo[2] = {0, 0};
    if (FILL_PATH(o->path)) {
        setup_fill_scene();
        setup_fill_variant(o->path);
    } else {
        if (build_sphere(&m, o->level) != 0) {
            fprintf(stderr, "sphere_bench: out of memory building the level-%d sphere\n", o->level);
            return 1;
        }
        setup_lit_scene(o);
        switch (o->path) {
        case PATH_ARRAYS:
            glEnableClientState(GL_VERTEX_ARRAY);
            glEnableClientState(GL_NORMAL_ARRAY);
            glVertexPointer(3, GL_FLOAT, 0, m.pos);
            glNormalPointer(GL_FLOAT, 0, m.nrm);
            break;
        case PATH_VBO: {
            GLsizeiptr bytes = (GLsizeiptr)(m.n_vertices * 3 * sizeof(float));
            glGenBuffers(2, vbo);
            glEnableClientState(GL_VERTEX_ARRAY);
            glEnableClientState(GL_NORMAL_ARRAY);
            glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
            glBufferData(GL_ARRAY_BUFFER, bytes, m.pos, GL_STATIC_DRAW);
            glVertexPointer(3, GL_FLOAT, 0, NULL);
            glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
            glBufferData(GL_ARRAY_BUFFER, bytes, m.nrm, GL_STATIC_DRAW);
            glNormalPointer(GL_FLOAT, 0, NULL);
            glBindBuffer(GL_ARRAY_BUFFER, 0);
            break;
        }
        case PATH_LIST:
            list = glGenLists(1);
            glNewList(list, GL_COMPILE);
            draw_immediate(&m);
            glEndList();
            break;
        default:
            break;
        }
    }

    int total = o->warmup + o->frames + 1; /* the last frame is drawn untimed, for --out */
    double t0 = 0.0, t1 = 0.0, c0 = 0.0, c1 = 0.0;
    for (int f = 0; f < total; f++) {
        if (f == o->warmup) {
            t0 = now_s();
            c0 = cpu_s();
        }
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        switch (o->path) {
        case PATH_ARRAYS:
        case PATH_VBO:
            glDrawArrays(GL_TRIANGLES, 0, (GLsizei)m.n_vertices);
            break;
        case PATH_LIST:
            glCallList(list);
            break;
        case PATH_IMMEDIATE:
            draw_immediate(&m);
            break;
        default:
            draw_fill(o->path);
            break;
        }
        glFinish();
        if (f == o->warmup + o->frames - 1) {
            t1 = now_s();
            c1 = cpu_s();
        }
        if (f < total - 1)
            present(o);
    }
    GLenum err = glGetError();
    if (err != GL_NO_ERROR) {
        fprintf(stderr, "sphere_bench: GL error 0x%04x\n", err);
        return 1;
    }
    if (o->out && write_ppm(o->out, o->width, o->height) != 0)
        return 1;

    double seconds = o->frames > 0 ? t1 - t0 : 0.0;
    double cpu_seconds = o->frames > 0 ? c1 - c0 : 0.0;
    double fps = seconds > 0.0 ? o->frames / seconds : 0.0;
    printf("mesa backend=%s renderer=%s path=%s", backend, short_renderer, path_names[o->path]);
    if (FILL_PATH(o->path)) {
        double fragments = (double)FILL_QUADS * o->width * o->height;
        printf(" quads=%d width=%d height=%d frames=%d seconds=%.3f cpu_seconds=%.3f fps=%.2f "
               "fragments_per_s=%.3e\n",
               FILL_QUADS, o->width, o->height, o->frames, seconds, cpu_seconds, fps, fragments * fps);
    } else {
        size_t n_triangles = m.n_vertices / 3;
        printf(" shade=%s lights=%d light_kind=%s level=%d triangles=%zu width=%d height=%d frames=%d "
               "seconds=%.3f cpu_seconds=%.3f fps=%.2f tris_per_s=%.3e\n",
               o->flat ? "flat" : "smooth", o->lights, o->positional ? "positional" : "distant", o->level,
               n_triangles, o->width, o->height, o->frames, seconds, cpu_seconds, fps,
               (double)n_triangles * fps);
    }
    fflush(stdout);
    if (list)
        glDeleteLists(list, 1);
    if (vbo[0])
        glDeleteBuffers(2, vbo);
    free(m.pos);
    free(m.nrm);
    return 0;
}

/* ---------------------------------------------------------------- command line */

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sphere_bench [options]\n"
            "  --path arrays|vbo|list|immediate|fill|blend|bilinear|trilinear\n"
            "                        drawing path (default arrays); fill = %d full-screen quads,\n"
            "                        blend = the quads blended, bilinear/trilinear = the quads textured\n"
            "  --lights 1|8          number of lights (default 1)\n"
            "  --shade smooth|flat   GL_SMOOTH or GL_FLAT (default smooth)\n"
            "  --positional          lights at w=1 (default distant, w=0)\n"
            "  --level N             subdivision level 0..%d, 4*4^N triangles (default 8)\n"
            "  --size WxH            framebuffer size (default 1920x1080)\n"
            "  --frames N            timed frames (default 50; 0 = just draw one frame for --out)\n"
            "  --warmup N            untimed frames first (default 3)\n"
#ifndef USE_OSMESA
            "  --swap                also glutSwapBuffers after each frame\n"
#endif
            "  --out FILE.ppm        write the frame drawn after the timed ones\n",
            FILL_QUADS, MAX_LEVEL);
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || *end || end == s || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

static int parse(int argc, char **argv, struct options *o)
{
    *o = (struct options){PATH_ARRAYS, 1, 0, 0, 8, 1920, 1080, 50, 3, 0, NULL};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int ok = 1;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            exit(0);
        } else if (!strcmp(a, "--positional")) {
            o->positional = 1;
        } else if (!strcmp(a, "--swap")) {
            o->swap = 1;
        } else if (!v) {
            ok = 0;
        } else if (!strcmp(a, "--path")) {
            ok = 0;
            for (int p = 0; p <= LAST_PATH; p++)
                if (!strcmp(v, path_names[p])) {
                    o->path = (enum path)p;
                    ok = 1;
                }
            i++;
        } else if (!strcmp(a, "--lights")) {
            ok = parse_int(v, 1, 8, &o->lights) == 0 && (o->lights == 1 || o->lights == 8);
            i++;
        } else if (!strcmp(a, "--shade")) {
            ok = !strcmp(v, "smooth") || !strcmp(v, "flat");
            o->flat = !strcmp(v, "flat");
            i++;
        } else if (!strcmp(a, "--level")) {
            ok = parse_int(v, 0, MAX_LEVEL, &o->level) == 0;
            i++;
        } else if (!strcmp(a, "--size")) {
            ok = sscanf(v, "%dx%d", &o->width, &o->height) == 2 && o->width > 0 && o->height > 0 &&
                 o->width <= 16384 && o->height <= 16384;
            i++;
        } else if (!strcmp(a, "--frames")) {
            ok = parse_int(v, 0, 1000000, &o->frames) == 0;
            i++;
        } else if (!strcmp(a, "--warmup")) {
            ok = parse_int(v, 0, 1000000, &o->warmup) == 0;
            i++;
        } else if (!strcmp(a, "--out")) {
            o->out = v;
            i++;
        } else {
            ok = 0;
        }
        if (!ok) {
            fprintf(stderr, "sphere_bench: bad argument `%s`%s%s\n", a, v ? " " : "", v ? v : "");
            usage(stderr);
            return -1;
        }
    }
    return 0;
}

#ifdef USE_OSMESA

int main(int argc, char **argv)
{
    struct options o;
    if (parse(argc, argv, &o) != 0)
        return 2;
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    if (!ctx) {
        fprintf(stderr, "sphere_bench: OSMesaCreateContextExt failed\n");
        return 1;
    }
    void *buffer = malloc((size_t)o.width * (size_t)o.height * 4);
    if (!buffer || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, o.width, o.height)) {
        fprintf(stderr, "sphere_bench: OSMesaMakeCurrent failed\n");
        return 1;
    }
    int rc = run(&o, "osmesa");
    OSMesaDestroyContext(ctx);
    free(buffer);
    return rc;
}

#else

static struct options glut_options;
static int glut_rc = 1;

/* All the work happens in the first display callback, once the window exists and is mapped. */
static void display(void)
{
    glut_rc = run(&glut_options, "glut");
    glutLeaveMainLoop();
}

int main(int argc, char **argv)
{
    if (parse(argc, argv, &glut_options) != 0)
        return 2;
    /* GLUT sees only the program name: every option is ours. */
    int glut_argc = 1;
    char *glut_argv[] = {argv[0], NULL};
    glutInit(&glut_argc, glut_argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowPosition(0, 0);
    glutInitWindowSize(glut_options.width, glut_options.height);
    glutCreateWindow("sphere_bench");
    glutSetOption(GLUT_ACTION_ON_WINDOW_CLOSE, GLUT_ACTION_GLUTMAINLOOP_RETURNS);
    glutDisplayFunc(display);
    glutMainLoop();
    return glut_rc;
}

#endif
