/* real_double.h - instantiate a *.inc template in double precision: the
 * library's own functions, with their public names. (Include once per .c,
 * before the .inc files; see real_ld.h for the other instantiation.) */
#define REAL double
#define RNAME(n) n
#define RFN(f) f
#define RLIT(x) x
#define REAL_PI RLIT(3.14159265358979323846264338327950288)
