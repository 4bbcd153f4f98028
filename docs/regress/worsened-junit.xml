<?xml version="1.0" encoding="UTF-8"?>
<testsuites>
<testsuite name="ci-smoke" tests="3" failures="3">
  <testcase classname="ci-smoke" name="FSG/gotthard" time="0.467">
    <failure message="lap time 19.790 s vs baseline 19.283 s: +0.507 s (+2.63%), tolerance +0.039 s">lap time 19.790 s vs baseline 19.283 s: +0.507 s (+2.63%), tolerance +0.039 s
since: this run (compared with baseline ci_smoke_baseline.json)</failure>
  </testcase>
  <testcase classname="ci-smoke" name="small_track/gotthard" time="0.481">
    <failure message="lap time 9.668 s vs baseline 9.421 s: +0.247 s (+2.62%), tolerance +0.019 s">lap time 9.668 s vs baseline 9.421 s: +0.247 s (+2.62%), tolerance +0.019 s
since: this run (compared with baseline ci_smoke_baseline.json)</failure>
  </testcase>
  <testcase classname="ci-smoke" name="FSG-closed-loop/gotthard" time="1.118">
    <failure message="lap time 19.802 s vs baseline 19.300 s: +0.502 s (+2.60%), tolerance +0.039 s; closed-loop lap 20.010 s vs baseline 19.491 s: +0.519 s, tolerance +0.039 s">lap time 19.802 s vs baseline 19.300 s: +0.502 s (+2.60%), tolerance +0.039 s; closed-loop lap 20.010 s vs baseline 19.491 s: +0.519 s, tolerance +0.039 s
since: this run (compared with baseline ci_smoke_baseline.json)</failure>
  </testcase>
</testsuite>
</testsuites>
