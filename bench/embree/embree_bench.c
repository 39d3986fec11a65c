// embree_bench: the reference for illum-accel's ray-casting benchmark
// (crates/accel/benches/rays.rs), on Embree 3.
//
// Builds the lecture's tetrahedron sphere (the same recursion and float operations as
// illum_core::shapes::tetra_sphere, so the mesh is bit-identical: compare mesh_hash), traces
// the same rays one at a time with rtcIntersect1 / rtcOccluded1 on OpenMP threads, and prints
// one key=value line per thread count:
//   primary: a 45-degree pinhole camera at (0, 0, 3) looking down -z, one ray per pixel centre;
//   random:  origins uniform in the mesh's bounding box, directions uniform on the sphere
//            (rejection from the cube), from splitmix64 with a fixed seed;
//   shadow:  the random rays again as occlusion queries.
//
// `--obj FILE` traces the triangles of an OBJ instead (the Cornell box of the path tracer's tests),
// `--rays FILE` the rays of a file that crates/accel/benches/lanes.rs writes (`--write-rays`)
// instead of the random ones, and `--packet 16` traces in packets of 16 (rtcIntersect16 /
// rtcOccluded16, Embree's hybrid packet traversal, as Mitsuba 3's LLVM variants call it):
// scripts/bench-cornell-rays.sh compares them with illum on the same rays.
//
// Build with bench/embree/build.sh (needs libembree-dev); run:
//   bench/embree/embree_bench --level 9 --threads 1,2 --repeat 3
// Compile without -ffast-math and with -ffp-contract=off: the rays must be bit-identical to
// the Rust ones, which use no fused multiply-add.

#include <embree3/rtcore.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct { float x, y, z; } vec3;

static vec3 v3(float x, float y, float z) { vec3 v = {x, y, z}; return v; }

// v / |v| as glam's Vec3::normalize: v * (1 / sqrt(x*x + y*y + z*z)).
static vec3 normalize(vec3 v) {
    float inv = 1.0f / sqrtf(v.x * v.x + v.y * v.y + v.z * v.z);
    return v3(v.x * inv, v.y * inv, v.z * inv);
}

static vec3 midpoint(vec3 a, vec3 b) {
    return normalize(v3((a.x + b.x) / 2.0f, (a.y + b.y) / 2.0f, (a.z + b.z) / 2.0f));
}

// Triangle soup: three corners per triangle, in the lecture's order.
typedef struct { float *xyz; size_t n_triangles, cap; } soup;

static void emit(soup *s, vec3 a, vec3 b, vec3 c) {
    float *p = s->xyz + 9 * s->n_triangles++;
    vec3 v[3] = {a, b, c};
    for (int i = 0; i < 3; i++) { p[3 * i] = v[i].x; p[3 * i + 1] = v[i].y; p[3 * i + 2] = v[i].z; }
}

// The lecture's triangle(a, b, c, level): split into four by normalised edge midpoints.
static void subdivide(soup *s, vec3 a, vec3 b, vec3 c, int level) {
    if (level == 0) { emit(s, a, b, c); return; }
    vec3 ab = midpoint(a, b), bc = midpoint(b, c), ac = midpoint(a, c);
    subdivide(s, a, ab, ac, level - 1);
    subdivide(s, ab, b, bc, level - 1);
    subdivide(s, c, ac, bc, level - 1);
    subdivide(s, ab, bc, ac, level - 1);
}

static soup tetra_sphere(int level) {
    soup s;
    s.cap = (size_t)4 << (2 * level);
    s.n_triangles = 0;
    s.xyz = malloc(9 * sizeof(float) * s.cap);
    vec3 v0 = normalize(v3(0.0f, 0.0f, 1.0f));
    vec3 v1 = normalize(v3(0.0f, 0.942809f, -0.333333f));
    vec3 v2 = normalize(v3(-0.816497f, -0.471405f, -0.333333f));
    vec3 v3_ = normalize(v3(0.816497f, -0.471405f, -0.333333f));
    subdivide(&s, v0, v1, v2, level);
    subdivide(&s, v3_, v2, v1, level);
    subdivide(&s, v0, v3_, v1, level);
    subdivide(&s, v0, v2, v3_, level);
    return s;
}

// FNV-1a over the corner coordinates' bits, as rays.rs's mesh_hash.
// The triangles of a Wavefront OBJ's `v` and `f` lines (polygons fanned from their first corner;
// `f` corners as `i`, `i/t`, `i//n` or `i/t/n`, negative indices counted from the end), for
// `--obj`: the scene of the path tracer's Cornell box, crates/pathtrace/tests/data/cornell.
static soup load_obj(const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) { fprintf(stderr, "%s: cannot open\n", path); exit(2); }
    size_t nv = 0, cap_v = 64;
    float *v = malloc(3 * sizeof(float) * cap_v);
    soup s = {malloc(9 * sizeof(float) * 64), 0, 64};
    char line[1024];
    int lineno = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (line[0] == 'v' && line[1] == ' ') {
            if (nv == cap_v) { cap_v *= 2; v = realloc(v, 3 * sizeof(float) * cap_v); }
            if (sscanf(line + 2, "%f %f %f", &v[3 * nv], &v[3 * nv + 1], &v[3 * nv + 2]) != 3) {
                fprintf(stderr, "%s:%d: bad vertex\n", path, lineno); exit(2);
            }
            nv++;
        } else if (line[0] == 'f' && line[1] == ' ') {
            long idx[64];
            int n = 0;
            for (char *tok = strtok(line + 2, " \t\r\n"); tok && n < 64; tok = strtok(NULL, " \t\r\n")) {
                long i = strtol(tok, NULL, 10);
                i = i < 0 ? (long)nv + i : i - 1;
                if (i < 0 || i >= (long)nv) { fprintf(stderr, "%s:%d: bad index\n", path, lineno); exit(2); }
                idx[n++] = i;
            }
            for (int k = 1; k + 1 < n; k++) {
                if (s.n_triangles == s.cap) { s.cap *= 2; s.xyz = realloc(s.xyz, 9 * sizeof(float) * s.cap); }
                long c[3] = {idx[0], idx[k], idx[k + 1]};
                float *p = s.xyz + 9 * s.n_triangles++;
                for (int j = 0; j < 3; j++) memcpy(p + 3 * j, v + 3 * c[j], 3 * sizeof(float));
            }
        }
    }
    fclose(f);
    free(v);
    return s;
}

static uint64_t mesh_hash(const soup *s) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < 9 * s->n_triangles; i++) {
        uint32_t bits;
        memcpy(&bits, &s->xyz[i], 4);
        h = (h ^ bits) * 0x00000100000001b3ull;
    }
    return h;
}

// Origins and directions; `span`, when not NULL, holds each ray's (tnear, tfar), else they are
// (0, ∞).
typedef struct { float *o, *d; size_t n; float *span; } rays;

static rays alloc_rays(size_t n) {
    rays r = {malloc(3 * sizeof(float) * n), malloc(3 * sizeof(float) * n), n, NULL};
    return r;
}

// Rays from a file of little-endian f32 records (origin, direction, tnear, tfar), as
// crates/accel/benches/lanes.rs writes them with --write-rays.
static rays read_rays(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) { fprintf(stderr, "%s: cannot open\n", path); exit(2); }
    fseek(f, 0, SEEK_END);
    long bytes = ftell(f);
    fseek(f, 0, SEEK_SET);
    if (bytes <= 0 || bytes % 32) { fprintf(stderr, "%s: not a whole number of 32-byte rays\n", path); exit(2); }
    size_t n = (size_t)bytes / 32;
    rays r = alloc_rays(n);
    r.span = malloc(2 * sizeof(float) * n);
    float rec[8];
    for (size_t i = 0; i < n; i++) {
        if (fread(rec, sizeof rec, 1, f) != 1) { fprintf(stderr, "%s: short read\n", path); exit(2); }
        memcpy(r.o + 3 * i, rec, 3 * sizeof(float));
        memcpy(r.d + 3 * i, rec + 3, 3 * sizeof(float));
        memcpy(r.span + 2 * i, rec + 6, 2 * sizeof(float));
    }
    fclose(f);
    return r;
}

static void set_ray(rays *r, size_t i, vec3 o, vec3 d) {
    r->o[3 * i] = o.x; r->o[3 * i + 1] = o.y; r->o[3 * i + 2] = o.z;
    r->d[3 * i] = d.x; r->d[3 * i + 1] = d.y; r->d[3 * i + 2] = d.z;
}

static const float TAN_HALF_FOV = 0.41421356f;

static rays primary_rays(unsigned width, unsigned height) {
    rays r = alloc_rays((size_t)width * height);
    float aspect = (float)width / (float)height, w = (float)width, h = (float)height;
    size_t i = 0;
    for (unsigned y = 0; y < height; y++)
        for (unsigned x = 0; x < width; x++) {
            float px = (2.0f * ((float)x + 0.5f) / w - 1.0f) * aspect * TAN_HALF_FOV;
            float py = (1.0f - 2.0f * ((float)y + 0.5f) / h) * TAN_HALF_FOV;
            set_ray(&r, i++, v3(0.0f, 0.0f, 3.0f), normalize(v3(px, py, -1.0f)));
        }
    return r;
}

// splitmix64 (Steele, Lea and Flood 2014), top 24 bits as a float in [0, 1).
static uint64_t rng_state;
static float next_f32(void) {
    rng_state += 0x9e3779b97f4a7c15ull;
    uint64_t z = rng_state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (float)(z >> 40) * (1.0f / 16777216.0f);
}

static rays random_rays(size_t n, vec3 lo, vec3 hi) {
    rays r = alloc_rays(n);
    rng_state = 0x12345678ull;
    for (size_t i = 0; i < n; i++) {
        float ox = lo.x + (hi.x - lo.x) * next_f32();
        float oy = lo.y + (hi.y - lo.y) * next_f32();
        float oz = lo.z + (hi.z - lo.z) * next_f32();
        vec3 d;
        for (;;) {
            float dx = 2.0f * next_f32() - 1.0f;
            float dy = 2.0f * next_f32() - 1.0f;
            float dz = 2.0f * next_f32() - 1.0f;
            float l2 = dx * dx + dy * dy + dz * dz;
            if (l2 > 1.0e-4f && l2 <= 1.0f) { d = v3(dx, dy, dz); break; }
        }
        set_ray(&r, i, v3(ox, oy, oz), normalize(d));
    }
    return r;
}

static double now(clockid_t clock) {
    struct timespec t;
    clock_gettime(clock, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void init_ray(struct RTCRay *ray, const rays *r, size_t i) {
    ray->org_x = r->o[3 * i]; ray->org_y = r->o[3 * i + 1]; ray->org_z = r->o[3 * i + 2];
    ray->dir_x = r->d[3 * i]; ray->dir_y = r->d[3 * i + 1]; ray->dir_z = r->d[3 * i + 2];
    ray->tnear = r->span ? r->span[2 * i] : 0.0f;
    ray->tfar = r->span ? r->span[2 * i + 1] : INFINITY;
    ray->time = 0.0f;
    ray->mask = 0xffffffffu;
    ray->id = 0;
    ray->flags = 0;
}

typedef struct { double wall, cpu; long hits; double tsum; } result;

// The rays in packets of 16 (rtcIntersect16 / rtcOccluded16, consecutive rays in one packet, the
// last one padded with invalid lanes): Embree's packet traversal, which switches to one ray at a
// time when few lanes stay active (its "hybrid" mode), as Mitsuba 3's LLVM variants call it.
static result trace16(RTCScene scene, const rays *r, int shadow, int coherent) {
    long hits = 0;
    double tsum = 0.0;
    double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
    long n_packets = (long)((r->n + 15) / 16);
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : hits, tsum)
    for (long p = 0; p < n_packets; p++) {
        struct RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        int valid[16];
        struct RTCRayHit16 rh;
        for (int k = 0; k < 16; k++) {
            size_t i = (size_t)p * 16 + (size_t)k;
            valid[k] = i < r->n ? -1 : 0;
            size_t j = i < r->n ? i : 0;
            rh.ray.org_x[k] = r->o[3 * j]; rh.ray.org_y[k] = r->o[3 * j + 1]; rh.ray.org_z[k] = r->o[3 * j + 2];
            rh.ray.dir_x[k] = r->d[3 * j]; rh.ray.dir_y[k] = r->d[3 * j + 1]; rh.ray.dir_z[k] = r->d[3 * j + 2];
            rh.ray.tnear[k] = r->span ? r->span[2 * j] : 0.0f;
            rh.ray.tfar[k] = r->span ? r->span[2 * j + 1] : INFINITY;
            rh.ray.time[k] = 0.0f;
            rh.ray.mask[k] = 0xffffffffu;
            rh.ray.id[k] = 0;
            rh.ray.flags[k] = 0;
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        if (shadow) {
            rtcOccluded16(valid, scene, &ctx, &rh.ray);
            for (int k = 0; k < 16; k++)
                if (valid[k] && rh.ray.tfar[k] == -INFINITY) hits++;
        } else {
            rtcIntersect16(valid, scene, &ctx, &rh);
            for (int k = 0; k < 16; k++)
                if (valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) { hits++; tsum += rh.ray.tfar[k]; }
        }
    }
    result res = {now(CLOCK_MONOTONIC) - w0, now(CLOCK_PROCESS_CPUTIME_ID) - c0, hits, tsum};
    return res;
}

static result trace(RTCScene scene, const rays *r, int shadow, int coherent) {
    long hits = 0;
    double tsum = 0.0;
    double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
#pragma omp parallel for schedule(dynamic, 4096) reduction(+ : hits, tsum)
    for (long i = 0; i < (long)r->n; i++) {
        struct RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        if (shadow) {
            struct RTCRay ray;
            init_ray(&ray, r, (size_t)i);
            rtcOccluded1(scene, &ctx, &ray);
            if (ray.tfar == -INFINITY) hits++;
        } else {
            struct RTCRayHit rh;
            init_ray(&rh.ray, r, (size_t)i);
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &ctx, &rh);
            if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) { hits++; tsum += rh.ray.tfar; }
        }
    }
    result res = {now(CLOCK_MONOTONIC) - w0, now(CLOCK_PROCESS_CPUTIME_ID) - c0, hits, tsum};
    return res;
}

static RTCScene build_scene(RTCDevice device, const soup *s, double *seconds, double *cpu_seconds) {
    RTCScene scene = rtcNewScene(device);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    size_t n = s->n_triangles;
    float *vb = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n);
    unsigned *ib = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n);
    memcpy(vb, s->xyz, 9 * sizeof(float) * n);
    for (size_t i = 0; i < 3 * n; i++) ib[i] = (unsigned)i;
    double t1 = now(CLOCK_MONOTONIC), c1 = now(CLOCK_PROCESS_CPUTIME_ID);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    // Time the build only, not the copy into Embree's buffers (illum's timing likewise starts
    // once the mesh has been handed over).
    *seconds = now(CLOCK_MONOTONIC) - t1;
    *cpu_seconds = now(CLOCK_PROCESS_CPUTIME_ID) - c1;
    return scene;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof(double), cmp_double);
    return v[n / 2];
}

int main(int argc, char **argv) {
    int level = 9, repeat = 3;
    unsigned width = 1920, height = 1080;
    size_t n_random = (size_t)1 << 21;
    int threads[8] = {1, 2}, n_threads = 2;
    const char *obj = NULL;
    int packet = 1;
    const char *ray_file = NULL;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--level")) level = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--repeat")) repeat = atoi(argv[i + 1]) > 0 ? atoi(argv[i + 1]) : 1;
        else if (!strcmp(argv[i], "--width")) width = (unsigned)atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--height")) height = (unsigned)atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--obj")) obj = argv[i + 1];
        else if (!strcmp(argv[i], "--packet")) packet = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--rays")) ray_file = argv[i + 1];
        else if (!strcmp(argv[i], "--random")) n_random = (size_t)atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--threads")) {
            n_threads = 0;
            for (char *tok = strtok(argv[i + 1], ","); tok && n_threads < 8; tok = strtok(NULL, ","))
                threads[n_threads++] = atoi(tok);
        } else { fprintf(stderr, "unknown option %s\n", argv[i]); return 2; }
    }
    if (packet != 1 && packet != 16) { fprintf(stderr, "--packet must be 1 or 16\n"); return 2; }
    if (level < 0 || level > 10) { fprintf(stderr, "level must be 0..10\n"); return 2; }
    soup s = obj ? load_obj(obj) : tetra_sphere(level);
    vec3 lo = v3(INFINITY, INFINITY, INFINITY), hi = v3(-INFINITY, -INFINITY, -INFINITY);
    for (size_t i = 0; i < 3 * s.n_triangles; i++) {
        const float *p = s.xyz + 3 * i;
        lo = v3(fminf(lo.x, p[0]), fminf(lo.y, p[1]), fminf(lo.z, p[2]));
        hi = v3(fmaxf(hi.x, p[0]), fmaxf(hi.y, p[1]), fmaxf(hi.z, p[2]));
    }
    rays primary = primary_rays(width, height);
    rays random = ray_file ? read_rays(ray_file) : random_rays(n_random, lo, hi);
    uint64_t hash = mesh_hash(&s);

    for (int k = 0; k < n_threads; k++) {
        int nt = threads[k];
        char config[64];
        snprintf(config, sizeof config, "threads=%d", nt);
        RTCDevice device = rtcNewDevice(config);
        if (!device) { fprintf(stderr, "rtcNewDevice failed: %d\n", rtcGetDeviceError(NULL)); return 1; }
        omp_set_num_threads(nt);
        double *builds = malloc(sizeof(double) * (size_t)repeat), *build_cpu = malloc(sizeof(double) * (size_t)repeat);
        RTCScene scene = NULL;
        for (int r = 0; r < repeat; r++) {
            if (scene) rtcReleaseScene(scene);
            scene = build_scene(device, &s, &builds[r], &build_cpu[r]);
        }
        double w[3][16], c[3][16];
        result res[3];
        int reps = repeat < 16 ? repeat : 16;
        for (int kind = 0; kind < 3; kind++)
            for (int r = 0; r < reps; r++) {
                result (*f)(RTCScene, const rays *, int, int) = packet == 16 ? trace16 : trace;
                res[kind] = kind == 0 ? f(scene, &primary, 0, 1) : f(scene, &random, kind == 2, 0);
                w[kind][r] = res[kind].wall;
                c[kind][r] = res[kind].cpu;
            }
        double n[3] = {(double)primary.n, (double)random.n, (double)random.n};
        double mw[3], mc[3];
        for (int kind = 0; kind < 3; kind++) {
            mw[kind] = n[kind] / median(w[kind], reps) / 1e6;
            mc[kind] = n[kind] / median(c[kind], reps) / 1e6;
        }
        printf("embree version=%d.%d.%d packet=%d level=%d triangles=%zu mesh_hash=%016llx threads=%d build_s=%.4f build_cpu_s=%.4f "
               "primary_mrays=%.3f random_mrays=%.3f shadow_mrays=%.3f "
               "primary_cpu_mrays=%.3f random_cpu_mrays=%.3f shadow_cpu_mrays=%.3f "
               "primary_rays=%zu primary_hits=%ld primary_tsum=%.3f "
               "random_rays=%zu random_hits=%ld random_tsum=%.3f shadow_hits=%ld\n",
               RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, packet, level, s.n_triangles,
               (unsigned long long)hash, nt, median(builds, repeat), median(build_cpu, repeat), mw[0], mw[1], mw[2], mc[0], mc[1], mc[2],
               primary.n, res[0].hits, res[0].tsum, random.n, res[1].hits, res[1].tsum, res[2].hits);
        fflush(stdout);
        rtcReleaseScene(scene);
        rtcReleaseDevice(device);
        free(builds);
        free(build_cpu);
    }
    return 0;
}
