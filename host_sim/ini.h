/* The one line parser of the host's text files (rotor, vehicle, optimizer spec, mission) and
 * the strict number rule shared with the command line. See docs/robustness.md.
 *
 * Lines: a UTF-8 BOM at the start is skipped; "\r\n" ends are accepted; a line holds at most
 * INI_LINE_MAX - 1 characters; a NUL byte is an error. A comment starts at '#' or ';' at the
 * start of a line, after a blank or right after the '='; glued to text ("rotor#2") they are part
 * of the value. A
 * value in double quotes keeps everything between them ("Rotor #2; test"), and only a blank or
 * a comment may follow the closing quote. "[name]" opens a section; "key = value" sets a key
 * once (a second time is an error naming both lines). Errors read "FILE:LINE: KEY: message". */
#ifndef QP_INI_H
#define QP_INI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define INI_LINE_MAX 1024
#define INI_MAX_KEYS 160
#define INI_FILE_MAX (1 << 16)

/* Strict number: the whole text is one decimal or hex floating-point number, finite, and
 * representable as a float (0 or 1.18e-38 <= |x| <= 3.40e38), so a file reads the same in the
 * float and the double build. Returns NULL when v was set, else what is wrong with the text. */
const char *num_parse(const char *s, double *v);
/* Strict whole number in lo..hi (no fraction, no exponent tricks such as 2.7 or 1e10). */
const char *num_parse_int(const char *s, long lo, long hi, long *v);

/* Read a whole text file into buf (NUL-terminated). Directories, other non-regular files
 * (devices, pipes), unreadable files and files larger than cap - 1 bytes are reported as such. Returns 0, or -1 with "PATH: message" in err. */
int ini_read_file(const char *path, char *buf, size_t cap, size_t *len, char *err, size_t errlen);

/* The next line of a text file into buf (without its line end, NUL-terminated). Returns its
 * length, or TEXT_EOF at the end, TEXT_NUL for a NUL byte in the line (not a text file: fgets
 * would cut the line there and the rest would vanish), TEXT_LONG for a line of cap - 1
 * characters or more (fgets would split it into two lines). */
#define TEXT_EOF (-1)
#define TEXT_NUL (-2)
#define TEXT_LONG (-3)
int text_read_line(FILE *f, char *buf, size_t cap);
/* The message for a negative text_read_line result other than TEXT_EOF. */
const char *text_line_error(int rc);

typedef enum { INI_END = 0, INI_SECTION = 1, INI_KEY = 2, INI_LINE = 3, INI_ERROR = -1 } ini_event;

typedef struct {
    char section[32], key[48];
    int line;
} ini_seen;

typedef struct {
    const char *file;              /* name used in messages */
    const char *text;
    size_t len, pos;
    int line;                      /* current line, 1-based */
    bool words;                    /* line mode (mission): no sections or keys, INI_LINE events */
    bool keys_global;              /* a key may be given once in the whole file, whatever its section */
    const char *const *sections;   /* known section names, NULL-terminated (NULL: no sections allowed) */
    bool keys_before_section;      /* keys outside any section are allowed */
    char buf[INI_LINE_MAX];
    char section[32];
    char *key, *value;             /* INI_KEY: both; INI_LINE: value is the line without comment */
    ini_seen seen[INI_MAX_KEYS];
    int n_seen;
    char *err;
    size_t errlen;
} ini_reader;

void ini_begin(ini_reader *r, const char *file, const char *text, size_t len, char *err, size_t errlen);
/* Next section, key or line; INI_ERROR with the message in err. */
ini_event ini_next(ini_reader *r);

/* "FILE:LINE: KEY: message" (line 0: no line, key NULL: no key); always returns -1. Bounded:
 * any path length is safe. */
int ini_fail_at(ini_reader *r, int line, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* The same at the current line and key. */
int ini_fail(ini_reader *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Line where [section] key was given (0 when absent). */
int ini_line_of(const ini_reader *r, const char *section, const char *key);
/* An error at the line of [section] key (the whole-file checks): "FILE:LINE: [section] key: msg". */
int ini_fail_key(ini_reader *r, const char *section, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Typed values of the current key; each returns 0, or -1 with the error set. */
int ini_real(ini_reader *r, double *v);
int ini_int(ini_reader *r, long lo, long hi, long *v);
int ini_bool(ini_reader *r, bool *v);
/* One of names[0..n-1]; the message lists them. */
int ini_enum(ini_reader *r, const char *const *names, int n, int *v);
/* Comma-separated numbers, 1..max of them. */
int ini_list(ini_reader *r, double *v, int max, int *n);
/* Free text of at most cap - 1 bytes (longer: an error, not a truncation). */
int ini_text(ini_reader *r, char *out, size_t cap);
/* Split the current value at commas (trimmed items, in place); at most max, none empty. */
int ini_items(ini_reader *r, char **items, int max, int *n);
/* Split an INI_LINE at blanks (in place); returns the count, at most max (more: an error). */
int ini_words(ini_reader *r, char **w, int max, int *n);

#ifdef __cplusplus
}
#endif

#endif
