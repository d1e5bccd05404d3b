/* real_ld.h - instantiate a *.inc template in long double: the reference
 * evaluation of the paper's path (names end in _ld). */
#define REAL long double
#define RNAME(n) n##_ld
#define RFN(f) f##l
#define RLIT(x) x##L
#define REAL_PI RLIT(3.14159265358979323846264338327950288)
#define TSB_REAL_IS_LD 1
