/* A cmocka main that runs one named test, so CTest registers each test by its own name.
 * With no argument it runs the whole group. A name that matches no test fails, so a typo in
 * tests/CMakeLists.txt cannot pass silently. */
#ifndef RG_TEST_RUNNER_H
#define RG_TEST_RUNNER_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#define RG_TEST_MAIN(group)                                                        \
    int main(int argc, char **argv)                                                \
    {                                                                              \
        size_t n = sizeof(group) / sizeof(group[0]);                               \
        if (argc < 2)                                                              \
            return cmocka_run_group_tests(group, NULL, NULL);                      \
        for (size_t i = 0; i < n; i++)                                             \
            if (strcmp(group[i].name, argv[1]) == 0)                               \
                return _cmocka_run_group_tests(argv[1], &group[i], 1, NULL, NULL); \
        fprintf(stderr, "no test named '%s' in this group\n", argv[1]);            \
        return 1;                                                                  \
    }

#endif
