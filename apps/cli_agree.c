/* Agreement of the ranks on their arguments and input files: each rank sends, per option, its
 * name, the head of its value, a digest of the value and one of the file it names; the options
 * are sorted by name (a stable sort: repeated options keep their order), so the order on the
 * command line does not matter. */
#include "cli_agree.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "rocketgym/error.h"

/* Each rank's own options, and the options that name an input file. */
static const char *const local_options[] = {"--threads", "--quiet", NULL};
static const char *const file_options[] = {"--config", "--policy", "--schedule", "--rows", NULL};

/* Text travels 6 bytes to a double (exact below 2^53): a name or a value's head of 47 bytes. An
 * entry: the name, the value's head, the value's digest and the file's (two 32-bit halves each). */
enum { TEXT_SLOTS = 8, TEXT_BYTES = 48, VALUE_AT = 8, VALUE_DIGEST_AT = 16, FILE_DIGEST_AT = 18, ENTRY = 20 };
_Static_assert(TEXT_BYTES == 6 * TEXT_SLOTS && VALUE_AT == TEXT_SLOTS && VALUE_DIGEST_AT == 2 * TEXT_SLOTS &&
                   FILE_DIGEST_AT == VALUE_DIGEST_AT + 2 && ENTRY == FILE_DIGEST_AT + 2,
               "the entry's layout");

typedef struct option_arg {
    char name[TEXT_BYTES]; // its head, for messages and the sort
    const char *arg;       // the whole argument
    size_t name_len;       // of the whole name
    const char *value;     // NULL: none
    int at;                // position on the command line (the stable sort's tie-break)
} option_arg;

static int listed(const char *const *list, const char *name)
{
    for (; *list; list++)
        if (strcmp(*list, name) == 0)
            return 1;
    return 0;
}

static uint64_t fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++)
        h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

#define FNV_START 14695981039346656037ull

/* A digest of the file at path: its bytes, or why it cannot be read (ranks that all fail agree,
 * and then fail alike). A FIFO or device is not read. */
static uint64_t file_digest(const char *path)
{
    uint64_t h = FNV_START;
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    struct stat st;
    if (fd < 0) {
        int e = errno;
        return fnv1a(h ^ 1, &e, sizeof e);
    }
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        unsigned kind = (unsigned)(st.st_mode & S_IFMT);
        close(fd);
        return fnv1a(h ^ 2, &kind, sizeof kind);
    }
    char buf[1 << 16];
    ssize_t n;
    while ((n = read(fd, buf, sizeof buf)) > 0)
        h = fnv1a(h, buf, (size_t)n);
    close(fd);
    return n < 0 ? h ^ 3 : h;
}

static void pack(double *out, const char *s, size_t n)
{
    for (int k = 0; k < TEXT_SLOTS; k++) {
        double v = 0;
        for (int j = 0; j < 6; j++) {
            size_t i = (size_t)k * 6 + (size_t)j;
            v = v * 256 + (i < n ? (unsigned char)s[i] : 0);
        }
        out[k] = v;
    }
}

static void unpack(const double *in, char *s)
{
    for (int k = 0; k < TEXT_SLOTS; k++) {
        uint64_t v = (uint64_t)in[k];
        for (int j = 5; j >= 0; j--, v >>= 8)
            s[k * 6 + j] = (char)(v & 0xff);
    }
    s[TEXT_BYTES - 1] = '\0';
}

static void put_digest(double *out, uint64_t d)
{
    out[0] = (double)(d >> 32);
    out[1] = (double)(d & 0xffffffffu);
}

static int by_name(const void *a, const void *b)
{
    const option_arg *x = a, *y = b;
    int c = strcmp(x->name, y->name);
    return c ? c : (x->at > y->at) - (x->at < y->at);
}

/* The options of argv (each rank's own left out), sorted; returns their number or -1. */
static int options_of(int argc, char **argv, option_arg **out)
{
    option_arg *o = calloc((size_t)(argc > 0 ? argc : 1), sizeof *o);
    int n = 0;
    if (!o)
        return -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *eq = strchr(a, '=');
        option_arg e = {.arg = a, .at = i};
        size_t len = strncmp(a, "--", 2) == 0 && eq ? (size_t)(eq - a) : strlen(a);
        e.name_len = len;
        snprintf(e.name, sizeof e.name, "%.*s", (int)(len < TEXT_BYTES - 1 ? len : TEXT_BYTES - 1), a);
        if (strncmp(a, "--", 2) == 0 && eq)
            e.value = eq + 1;
        else if (strncmp(a, "--", 2) == 0 && i + 1 < argc && strncmp(argv[i + 1], "--", 2) != 0)
            e.value = argv[++i]; // getopt_long took it as the option's value (no operands are left)
        if (!listed(local_options, e.name))
            o[n++] = e;
    }
    qsort(o, (size_t)n, sizeof *o, by_name);
    *out = o;
    return n;
}

static void fill(double *slot, const option_arg *e)
{
    char head[TEXT_BYTES];
    size_t vlen = e->value ? strlen(e->value) : 0;
    if (vlen < TEXT_BYTES)
        snprintf(head, sizeof head, "%s", e->value ? e->value : "");
    else
        snprintf(head, sizeof head, "%.*s...", TEXT_BYTES - 4, e->value);
    pack(slot, e->name, strlen(e->name));
    pack(slot + VALUE_AT, head, strlen(head));
    uint64_t v = fnv1a(FNV_START, e->arg, e->name_len);
    if (e->value)
        v = fnv1a(fnv1a(v, "=", 1), e->value, vlen);
    put_digest(slot + VALUE_DIGEST_AT, v);
    put_digest(slot + FILE_DIGEST_AT, e->value && listed(file_options, e->name) ? file_digest(e->value) : 0);
}

/* Writes why entries a (rank 0's) and b (rank r's) differ. */
static void explain(const char *tool, const double *a, const double *b, int r)
{
    char na[TEXT_BYTES], nb[TEXT_BYTES], va[TEXT_BYTES], vb[TEXT_BYTES];
    unpack(a, na);
    unpack(b, nb);
    unpack(a + VALUE_AT, va);
    unpack(b + VALUE_AT, vb);
    char why[4 * TEXT_BYTES + 128];
    if (strcmp(na, nb) == 0 && memcmp(a + VALUE_DIGEST_AT, b + VALUE_DIGEST_AT, 2 * sizeof *a) != 0)
        snprintf(why, sizeof why, "ranks 0 and %d were given different %s ('%s' and '%s')", r, na, va, vb);
    else if (strcmp(na, nb) == 0)
        snprintf(why, sizeof why, "ranks 0 and %d read different files for %s %s (the same name, other bytes)", r, na,
                 va);
    else if (*na && (!*nb || strcmp(na, nb) < 0))
        snprintf(why, sizeof why, "rank 0 was given %s, rank %d was not", na, r);
    else
        snprintf(why, sizeof why, "rank %d was given %s, rank 0 was not", r, nb);
    // One write per rank, so that the ranks' lines do not interleave.
    fprintf(stderr,
            "%s: --mpi: %s: every rank must be given the same options and input files (--threads and --quiet "
            "may differ)\n",
            tool, why);
}

int cli_agree(const char *tool, const rg_comm *comm, int argc, char **argv)
{
    option_arg *opt = NULL;
    double *mine = NULL, *all = NULL, *counts = malloc((size_t)comm->size * sizeof *counts);
    int n = options_of(argc, argv, &opt), rc = -1, most = 1;
    double count = n;
    // Every rank takes part in both gathers, whatever failed, so that none waits for another.
    int grc = counts ? comm->allgather(comm->ctx, &count, 1, counts) : RG_ENOMEM;
    for (int r = 0; !grc && r < comm->size; r++)
        most = counts[r] > most ? (int)counts[r] : most;
    size_t width = (size_t)most * ENTRY;
    if (!grc && !(mine = calloc(width, sizeof *mine)))
        grc = RG_ENOMEM;
    if (!grc && !(all = malloc((size_t)comm->size * width * sizeof *all)))
        grc = RG_ENOMEM;
    for (int i = 0; !grc && i < n; i++)
        fill(mine + (size_t)i * ENTRY, &opt[i]);
    if (!grc && n >= 0)
        grc = comm->allgather(comm->ctx, mine, (int)width, all);
    if (grc || n < 0) {
        cli_error(tool, "--mpi: the ranks cannot compare their arguments: %s", rg_strerror(grc ? grc : RG_ENOMEM));
        goto done;
    }
    int at = -1, who = -1;
    for (int r = 1; r < comm->size; r++)
        for (int i = 0; i < most && (at < 0 || i < at); i++)
            if (memcmp(all + (size_t)r * width + (size_t)i * ENTRY, all + (size_t)i * ENTRY, ENTRY * sizeof *all) !=
                0) {
                at = i, who = r;
                break;
            }
    rc = at >= 0;
    if (at >= 0)
        explain(tool, all + (size_t)at * ENTRY, all + (size_t)who * width + (size_t)at * ENTRY, who);
done:
    free(opt);
    free(mine);
    free(all);
    free(counts);
    return rc;
}
