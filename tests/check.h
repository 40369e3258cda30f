/* Tiny test helpers: each check prints one line; check_done() prints
 * "N passed, N failed" and returns the exit code. */
#ifndef SAREN_TEST_CHECK_H
#define SAREN_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_passed_, check_failed_;

#define CHECK(cond, ...)                                                                  \
  do {                                                                                    \
    if (cond) { check_passed_++; printf("ok   "); }                                       \
    else { check_failed_++; printf("FAIL %s:%d: ", __FILE__, __LINE__); }                 \
    printf(__VA_ARGS__);                                                                  \
    printf("\n");                                                                         \
  } while (0)

/* |a - b| <= tol (absolute) */
#define CHECK_NEAR(a, b, tol, what)                                                       \
  do {                                                                                    \
    double a_ = (a), b_ = (b), t_ = (tol);                                                \
    CHECK(fabs(a_ - b_) <= t_, "%s: %.9g vs %.9g (tol %.3g)", what, a_, b_, t_);          \
  } while (0)

/* |a - b| <= rel * |b| */
#define CHECK_REL(a, b, rel, what)                                                        \
  do {                                                                                    \
    double a_ = (a), b_ = (b), r_ = (rel);                                                \
    CHECK(fabs(a_ - b_) <= r_ * fabs(b_), "%s: %.9g vs %.9g (rel tol %.3g, rel err %.3g)", \
          what, a_, b_, r_, b_ != 0 ? fabs(a_ - b_) / fabs(b_) : fabs(a_));               \
  } while (0)

static inline int check_done(void) {
  printf("%d passed, %d failed\n", check_passed_, check_failed_);
  return check_failed_ ? 1 : 0;
}

#endif
