/* The tools' --help against the docs: each tool's option table in the docs (where docs/tools.md's
 * table of tools says it is documented) lists exactly the options of its --help, with the same
 * value names, in the same order; and its --help's "Usage:" lines name every option. --help comes
 * from the tool's option table (apps/cli_opts.c), so the docs cannot drift from the parser. */
#include <ctype.h>
#include <stdlib.h>

#include "testutil.h"

#define DOCS RG_SOURCE_DIR "/docs/"

enum { MAX_ROWS = 64 };

typedef struct list {
    char *item[MAX_ROWS];
    int n;
} list;

static void list_add(list *l, const char *s, size_t len)
{
    TU_CHECK(l->n < MAX_ROWS, "more than %d options", MAX_ROWS);
    l->item[l->n] = strndup(s, len);
    assert_non_null(l->item[l->n]);
    l->n++;
}

static void list_free(list *l)
{
    for (int i = 0; i < l->n; i++)
        free(l->item[i]);
    l->n = 0;
}

static char *list_text(const list *l, char *buf, size_t len)
{
    buf[0] = '\0';
    for (int i = 0; i < l->n; i++)
        snprintf(buf + strlen(buf), len - strlen(buf), "  %s\n", l->item[i]);
    return buf;
}

/* GitHub's anchor of a heading's text: lower case, punctuation dropped, spaces as '-'. */
static void slug(const char *text, size_t len, char *out, size_t outlen)
{
    size_t k = 0;
    for (size_t i = 0; i < len && k + 1 < outlen; i++) {
        unsigned char c = (unsigned char)text[i];
        if (isalnum(c) || c == '-' || c == '_')
            out[k++] = (char)tolower(c);
        else if (c == ' ')
            out[k++] = '-';
    }
    out[k] = '\0';
}

/* The options of the "| flag |" table that follows the heading whose anchor is anchor in the
 * markdown text: each row's first cell, without backticks. */
static void docs_options(const char *text, const char *file, const char *anchor, list *out)
{
    const char *line = text, *section = NULL;
    for (; *line; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : line + strlen(line)) {
        size_t len = strcspn(line, "\n");
        if (line[0] == '#') {
            const char *h = line + strspn(line, "#");
            h += strspn(h, " ");
            char s[256];
            slug(h, len - (size_t)(h - line), s, sizeof s);
            if (section && strcmp(s, anchor) != 0)
                break; // the next heading: the section had no table
            if (strcmp(s, anchor) == 0)
                section = line;
            continue;
        }
        if (!section || strncmp(line, "| flag |", 8) != 0)
            continue;
        line = strchr(line, '\n') + 1; // the separator row
        for (line = strchr(line, '\n') + 1; line[0] == '|'; line = strchr(line, '\n') + 1) {
            const char *cell = line + 1, *end = strchr(cell, '|');
            char buf[256];
            size_t k = 0;
            for (const char *c = cell; c < end && k + 1 < sizeof buf; c++)
                if (*c != '`')
                    buf[k++] = *c;
            while (k && buf[k - 1] == ' ')
                k--;
            buf[k] = '\0';
            list_add(out, buf + strspn(buf, " "), strlen(buf + strspn(buf, " ")));
        }
        return;
    }
    fail_msg("%s: no \"| flag |\" table under a heading #%s", file, anchor);
}

/* The option lines of --help ("  --name ARG   help"), as "--name ARG". */
static void help_options(const char *help, list *out)
{
    for (const char *line = help; *line; line += strcspn(line, "\n") + (line[strcspn(line, "\n")] != 0)) {
        if (strncmp(line, "  --", 4) != 0)
            continue;
        const char *name = line + 2, *gap = strstr(name, "  "), *eol = name + strcspn(name, "\n");
        list_add(out, name, (size_t)((gap && gap < eol ? gap : eol) - name));
    }
}

static void every_tool_help_lists_the_options_of_its_docs_table(void **state)
{
    (void)state;
    char *tools = tu_read_file(DOCS "tools.md", NULL);
    assert_non_null(tools);
    int checked = 0, failed = 0;
    // The table of tools: | `name` | what | [..](FILE#anchor) |
    for (const char *line = tools; *line; line += strcspn(line, "\n") + (line[strcspn(line, "\n")] != 0)) {
        char name[32], target[256], file[512], anchor[128], capture[1100], dir[1024];
        if (sscanf(line, "| `%31[a-z]` |", name) != 1)
            continue;
        const char *eol = line + strcspn(line, "\n"), *link = strstr(line, "](");
        if (!link || link > eol || sscanf(link, "](%255[^)])", target) != 1)
            continue;
        const char *hash = strchr(target, '#');
        assert_non_null(hash);
        snprintf(file, sizeof file, DOCS "%.*s", hash == target ? (int)strlen("tools.md") : (int)(hash - target),
                 hash == target ? "tools.md" : target);
        snprintf(anchor, sizeof anchor, "%s", hash + 1);
        char *doc = tu_read_file(file, NULL);
        TU_CHECK(doc != NULL, "%s (the docs of %s) cannot be read", file, name);
        list want = {{0}, 0}, got = {{0}, 0};
        docs_options(doc, file, anchor, &want);
        free(doc);

        char bin[1200];
        snprintf(bin, sizeof bin, RG_BIN_DIR "/%s", name);
        tu_tmpdir(dir, sizeof dir, "tool-docs");
        snprintf(capture, sizeof capture, "%s/cap", dir);
        const char *args[] = {"--help", NULL};
        tu_result r = tu_run(bin, args, capture);
        assert_int_equal(r.status, 0);
        help_options(r.out, &got);
        int same = want.n == got.n;
        for (int i = 0; same && i < want.n; i++)
            same = strcmp(want.item[i], got.item[i]) == 0;
        char a[4096], b[4096];
        if (!same) {
            print_message("FAIL %s: %s#%s lists\n%s--help lists\n%s", name, file, anchor, list_text(&want, a, sizeof a),
                          list_text(&got, b, sizeof b));
            failed++;
        }
        // The synopsis (the lines before the first blank one) names every option.
        const char *blank = strstr(r.out, "\n\n");
        for (int i = 0; i < got.n; i++) {
            char opt[64];
            snprintf(opt, sizeof opt, "%.*s", (int)strcspn(got.item[i], " ,"), got.item[i]);
            const char *at = strstr(r.out, opt);
            if (strcmp(opt, "--help") != 0 && (!at || at > blank)) {
                print_message("FAIL %s --help: its Usage lines do not name %s\n", name, opt);
                failed++;
            }
        }
        tu_result_free(&r);
        tu_remove_tree(dir);
        list_free(&want);
        list_free(&got);
        checked++;
    }
    free(tools);
    assert_int_equal(checked, 6);
    assert_int_equal(failed, 0);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(every_tool_help_lists_the_options_of_its_docs_table),
};

RG_TEST_MAIN(tests)
