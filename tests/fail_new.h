/* tests/fail_new.h — make C++ allocations fail on purpose (fail_new.cpp) */
#ifndef BW_TEST_FAIL_NEW_H
#define BW_TEST_FAIL_NEW_H
#ifdef __cplusplus
extern "C" {
#endif
/* the next n allocations by operator new succeed, the ones after throw
 * std::bad_alloc; n = -1 restores normal allocation */
void bw_test_fail_new_after(long n);
/* allocations by operator new so far (those that failed included) */
long bw_test_new_count(void);
#ifdef __cplusplus
}
#endif
#endif
