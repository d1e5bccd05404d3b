/* real_undef.h - ends an instantiation begun by real_double.h or real_ld.h. */
#undef REAL
#undef RNAME
#undef RFN
#undef RLIT
#undef REAL_PI
#undef TSB_REAL_IS_LD
