#pragma once
// Tests on the third-party robots of ../shared/robots: skipped where the folder is absent, failed
// instead when CI=true (CI has the folder beside the clone, so its absence there is a defect).

#include "testsupport.hpp"

#include <QtTest>

// Use at the top of a test function (it returns from it).
#define MARIONETTE_REQUIRE_SHARED_ROBOTS()                                                                  \
    do {                                                                                                   \
        if (!marionette::test::haveSharedRobots()) {                                                       \
            if (qgetenv("CI") == "true")                                                                   \
                QFAIL(qPrintable(QStringLiteral("CI=true and the shared robots are absent: ") + marionette::test::sharedRobotsDir())); \
            QSKIP("../shared/robots is absent");                                                           \
        }                                                                                                  \
    } while (false)
