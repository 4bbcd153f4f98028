<?xml version="1.0" encoding="UTF-8"?>
<testsuites>
<testsuite name="ci-smoke" tests="3" failures="3">
  <testcase classname="ci-smoke" name="FSG/gotthard" time="0.628">
    <failure message="lap time 19.964 s vs baseline 19.454 s: +0.510 s (+2.62%), tolerance +0.039 s">lap time 19.964 s vs baseline 19.454 s: +0.510 s (+2.62%), tolerance +0.039 s
since: this run (compared with baseline ../tests/regress/ci_smoke_baseline.json)</failure>
  </testcase>
  <testcase classname="ci-smoke" name="small_track/gotthard" time="0.468">
    <failure message="lap time 9.524 s vs baseline 9.259 s: +0.264 s (+2.86%), tolerance +0.019 s">lap time 9.524 s vs baseline 9.259 s: +0.264 s (+2.86%), tolerance +0.019 s
since: this run (compared with baseline ../tests/regress/ci_smoke_baseline.json)</failure>
  </testcase>
  <testcase classname="ci-smoke" name="FSG-closed-loop/gotthard" time="0.636">
    <failure message="lap time 19.532 s vs baseline 19.019 s: +0.513 s (+2.70%), tolerance +0.038 s; closed-loop lap 19.374 s vs baseline 18.948 s: +0.426 s, tolerance +0.038 s">lap time 19.532 s vs baseline 19.019 s: +0.513 s (+2.70%), tolerance +0.038 s; closed-loop lap 19.374 s vs baseline 18.948 s: +0.426 s, tolerance +0.038 s
since: this run (compared with baseline ../tests/regress/ci_smoke_baseline.json)</failure>
  </testcase>
</testsuite>
</testsuites>
