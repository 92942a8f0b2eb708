/* The one line parser of the host's text files, and the strict number rule (see ini.h). */
#include "ini.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

/* ---- numbers ------------------------------------------------------------------------------ */
/* The decimal syntax [+-](digits[.digits] | .digits)[(e|E)[+-]digits]: strtod alone also takes
 * "inf", "nan", hex and leading blanks. */
static bool decimal_syntax(const char *s)
{
    const char *p = s;
    if (*p == '+' || *p == '-') p++;
    size_t ni = strspn(p, "0123456789");
    p += ni;
    size_t nf = 0;
    if (*p == '.') {
        nf = strspn(p + 1, "0123456789");
        p += 1 + nf;
    }
    if (ni + nf == 0) return false;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') p++;
        size_t ne = strspn(p, "0123456789");
        if (ne == 0) return false;
        p += ne;
    }
    return *p == '\0';
}

const char *num_parse(const char *s, double *v)
{
    if (!s || !*s) return "no value";
    if (!decimal_syntax(s)) {
        const char *p = s + (*s == '+' || *s == '-');
        if (!strncasecmp(p, "nan", 3) || !strncasecmp(p, "inf", 3)) return "nan and inf are not accepted";
        char *end;
        errno = 0;
        (void)strtod(s, &end);
        if (end != s && !isspace((unsigned char)*s)) return "trailing text after the number";
        return "not a number";
    }
    errno = 0;
    double x = strtod(s, NULL);
    if (!isfinite(x) || fabs(x) > FLT_MAX) return "beyond the float range (|x| <= 3.4e38)";
    if (x != 0 && fabs(x) < FLT_MIN) return "too small for float (nonzero |x| >= 1.2e-38)";
    *v = x;
    return NULL;
}

const char *num_parse_int(const char *s, long lo, long hi, long *v)
{
    double x;
    const char *e = num_parse(s, &x);
    if (e) return e;
    if (x != floor(x) || x < (double)lo || x > (double)hi) return "not a whole number in range";
    *v = (long)x;
    return NULL;
}

/* ---- files -------------------------------------------------------------------------------- */
int text_read_line(FILE *f, char *buf, size_t cap)
{
    size_t n = 0;
    bool nul = false;
    int c = getc(f);
    if (c == EOF) return TEXT_EOF;
    for (; c != EOF && c != '\n'; c = getc(f)) {
        nul |= c == '\0';
        if (n + 1 < cap) buf[n] = (char)c;
        n++;
    }
    if (n > 0 && n + 1 < cap && buf[n - 1] == '\r') n--;
    if (nul) return TEXT_NUL;
    if (n + 1 >= cap) return TEXT_LONG;
    buf[n] = '\0';
    return (int)n;
}

const char *text_line_error(int rc)
{
    return rc == TEXT_NUL ? "NUL byte: not a text file" : rc == TEXT_LONG ? "line too long" : "read error";
}

int ini_read_file(const char *path, char *buf, size_t cap, size_t *len, char *err, size_t errlen)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        snprintf(err, errlen, "%s: cannot open (%s)", path, strerror(errno));
        return -1;
    }
    if (S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: is a directory, not a file", path);
        return -1;
    }
    if (!S_ISREG(st.st_mode)) { /* a device or a pipe could block or never end */
        snprintf(err, errlen, "%s: not a regular file", path);
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open (%s)", path, strerror(errno));
        return -1;
    }
    size_t n = fread(buf, 1, cap - 1, f);
    int bad = ferror(f), big = !bad && n == cap - 1 && fgetc(f) != EOF;
    fclose(f);
    if (bad) {
        snprintf(err, errlen, "%s: read error", path);
        return -1;
    }
    if (big) {
        snprintf(err, errlen, "%s: file larger than %zu bytes", path, cap - 1);
        return -1;
    }
    buf[n] = '\0';
    *len = n;
    return 0;
}

/* ---- messages ----------------------------------------------------------------------------- */
static int vfail(ini_reader *r, int line, const char *key, const char *fmt, va_list ap)
{
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    /* one snprintf of the whole message: a long path truncates, it cannot overrun */
    if (line > 0)
        snprintf(r->err, r->errlen, "%s:%d: %s%s%s", r->file, line, key ? key : "", key ? ": " : "", msg);
    else
        snprintf(r->err, r->errlen, "%s: %s%s%s", r->file, key ? key : "", key ? ": " : "", msg);
    return -1;
}

int ini_fail_at(ini_reader *r, int line, const char *key, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(r, line, key, fmt, ap);
    va_end(ap);
    return -1;
}

int ini_fail(ini_reader *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(r, r->line, r->key, fmt, ap);
    va_end(ap);
    return -1;
}

int ini_line_of(const ini_reader *r, const char *section, const char *key)
{
    for (int i = 0; i < r->n_seen; i++)
        if (!strcmp(r->seen[i].key, key) && (r->keys_global || !strcmp(r->seen[i].section, section)))
            return r->seen[i].line;
    return 0;
}

int ini_fail_key(ini_reader *r, const char *section, const char *key, const char *fmt, ...)
{
    char k[96];
    snprintf(k, sizeof k, "[%s] %s", section, key);
    va_list ap;
    va_start(ap, fmt);
    vfail(r, ini_line_of(r, section, key), k, fmt, ap);
    va_end(ap);
    return -1;
}

/* ---- lines -------------------------------------------------------------------------------- */
void ini_begin(ini_reader *r, const char *file, const char *text, size_t len, char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->file = file;
    r->text = text;
    r->len = len;
    r->err = err;
    r->errlen = errlen;
    if (len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3)) r->pos = 3; /* UTF-8 byte order mark */
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\r') s++;
    char *e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r')) *--e = '\0';
    return s;
}

static bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/* Cut the comment (a '#' or ';' at the start, after a blank or right after the '=', so that no
 * unquoted value starts with one). A '"' right after the '=' (or
 * at the start of a line) opens a quote that runs to the next '"'; elsewhere '"' is text. */
static int strip_comment(ini_reader *r, char *s)
{
    bool quoted = false;
    char prev = '=';
    for (char *p = s; *p; p++) {
        if (quoted) {
            quoted = *p != '"';
            continue;
        }
        if (*p == '"' && prev == '=') quoted = true;
        else if ((*p == '#' || *p == ';') && (p == s || blank(p[-1]) || p[-1] == '=')) {
            *p = '\0';
            break;
        }
        if (!blank(*p)) prev = *p;
    }
    if (quoted) return ini_fail_at(r, r->line, NULL, "unterminated quote");
    return 0;
}

/* A quoted value loses its quotes; text after the closing quote is an error. */
static int unquote(ini_reader *r)
{
    char *v = r->value;
    if (*v != '"') return 0;
    char *q = strchr(v + 1, '"');
    if (!q || q[1]) return ini_fail(r, "text after the closing quote");
    *q = '\0';
    r->value = v + 1;
    return 0;
}

/* Copy the next line into buf; -1 on a line too long or a NUL byte. 0 at the end of text. */
static int take_line(ini_reader *r)
{
    if (r->pos >= r->len) return 0;
    const char *s = r->text + r->pos;
    size_t rest = r->len - r->pos;
    const char *nl = memchr(s, '\n', rest);
    size_t n = nl ? (size_t)(nl - s) : rest;
    r->pos += n + (nl != NULL);
    r->line++;
    if (memchr(s, '\0', n)) return ini_fail_at(r, r->line, NULL, "NUL byte: not a text file");
    if (n >= sizeof r->buf) return ini_fail_at(r, r->line, NULL, "line longer than %d characters", INI_LINE_MAX - 1);
    memcpy(r->buf, s, n);
    r->buf[n] = '\0';
    return 1;
}

static int open_section(ini_reader *r, char *l)
{
    char *e = strchr(l, ']');
    if (!e || e[1]) return ini_fail_at(r, r->line, NULL, "malformed section header");
    *e = '\0';
    char *name = trim(l + 1);
    bool known = false;
    char list[256] = "";
    for (const char *const *s = r->sections; s && *s; s++) {
        known |= !strcmp(*s, name);
        size_t w = strlen(list);
        snprintf(list + w, sizeof list - w, "%s%s", w ? ", " : "", *s);
    }
    if (!known) return ini_fail_at(r, r->line, NULL, "unknown section [%s] (known: %s)", name, list[0] ? list : "none");
    snprintf(r->section, sizeof r->section, "%s", name);
    return 0;
}

static int record_key(ini_reader *r)
{
    if (strlen(r->key) >= sizeof r->seen[0].key) return ini_fail(r, "key too long");
    int prev = ini_line_of(r, r->section, r->key);
    if (prev) return ini_fail(r, "given twice (first at line %d)", prev);
    if (r->n_seen >= INI_MAX_KEYS) return ini_fail(r, "more than %d keys", INI_MAX_KEYS);
    ini_seen *s = &r->seen[r->n_seen++];
    snprintf(s->section, sizeof s->section, "%s", r->section);
    snprintf(s->key, sizeof s->key, "%s", r->key);
    s->line = r->line;
    return 0;
}

ini_event ini_next(ini_reader *r)
{
    for (;;) {
        int t = take_line(r);
        if (t <= 0) return t < 0 ? INI_ERROR : INI_END;
        r->key = NULL;
        if (strip_comment(r, r->buf)) return INI_ERROR;
        char *l = trim(r->buf);
        if (!*l) continue;
        if (r->words) {
            r->value = l;
            return INI_LINE;
        }
        if (*l == '[') return open_section(r, l) ? INI_ERROR : INI_SECTION;
        char *eq = strchr(l, '=');
        if (!eq) return (ini_event)ini_fail_at(r, r->line, NULL, "expected key = value");
        *eq = '\0';
        r->key = trim(l);
        r->value = trim(eq + 1);
        if (!*r->key) return (ini_event)ini_fail_at(r, r->line, NULL, "no key before '='");
        if (!r->section[0] && !r->keys_before_section) return (ini_event)ini_fail(r, "key outside a section");
        if (!*r->value) return (ini_event)ini_fail(r, "empty value");
        if (record_key(r) || unquote(r)) return INI_ERROR;
        return INI_KEY;
    }
}

/* ---- typed values ------------------------------------------------------------------------- */
int ini_real(ini_reader *r, double *v)
{
    const char *e = num_parse(r->value, v);
    return e ? ini_fail(r, "'%s': %s", r->value, e) : 0;
}

int ini_int(ini_reader *r, long lo, long hi, long *v)
{
    const char *e = num_parse_int(r->value, lo, hi, v);
    if (!e) return 0;
    if (!strcmp(e, "not a whole number in range")) return ini_fail(r, "'%s': must be a whole number in %ld..%ld", r->value, lo, hi);
    return ini_fail(r, "'%s': %s", r->value, e);
}

int ini_bool(ini_reader *r, bool *v)
{
    const char *t[] = {"true", "yes", "on", "1"}, *f[] = {"false", "no", "off", "0"};
    for (int i = 0; i < 4; i++) {
        if (!strcasecmp(r->value, t[i])) return *v = true, 0;
        if (!strcasecmp(r->value, f[i])) return *v = false, 0;
    }
    return ini_fail(r, "'%s': expected true or false", r->value);
}

int ini_enum(ini_reader *r, const char *const *names, int n, int *v)
{
    char list[320] = "";
    for (int i = 0; i < n; i++) {
        if (!strcmp(r->value, names[i])) return *v = i, 0;
        size_t w = strlen(list);
        snprintf(list + w, sizeof list - w, "%s%s", i ? ", " : "", names[i]);
    }
    return ini_fail(r, "'%s': expected one of %s", r->value, list);
}

int ini_items(ini_reader *r, char **items, int max, int *n)
{
    *n = 0;
    char *p = r->value;
    for (;;) {
        char *c = strchr(p, ',');
        if (c) *c = '\0';
        char *t = trim(p);
        if (!*t) return ini_fail(r, "empty item in the list");
        if (*n >= max) return ini_fail(r, "more than %d values", max);
        items[(*n)++] = t;
        if (!c) return 0;
        p = c + 1;
    }
}

int ini_list(ini_reader *r, double *v, int max, int *n)
{
    char *it[64];
    int k;
    if (max > 64) max = 64;
    if (ini_items(r, it, max, &k)) return -1;
    for (int i = 0; i < k; i++) {
        const char *e = num_parse(it[i], &v[i]);
        if (e) return ini_fail(r, "item %d '%s': %s", i + 1, it[i], e);
    }
    *n = k;
    return 0;
}

int ini_text(ini_reader *r, char *out, size_t cap)
{
    size_t n = strlen(r->value);
    if (n >= cap) return ini_fail(r, "longer than %zu characters", cap - 1);
    memcpy(out, r->value, n + 1);
    return 0;
}

int ini_words(ini_reader *r, char **w, int max, int *n)
{
    *n = 0;
    for (char *p = r->value; *p;) {
        while (blank(*p)) *p++ = '\0';
        if (!*p) break;
        if (*n >= max) return ini_fail_at(r, r->line, NULL, "more than %d fields", max);
        w[(*n)++] = p;
        while (*p && !blank(*p)) p++;
    }
    return 0;
}
