# Example .gitlab-ci.yml: a brake-control team's controller through absim's
# R13-H procedure on every commit, the result as a JUnit report (GitLab
# shows each check as a test; a FAIL or INVALID check turns the job red:
# absim test exits 4).  The controller is controller.c in your repository,
# written against absim's include/absim/controller.h (absim-controller(3));
# absim is built from its checkout here (scripts/install-deps, make).
absim-r13h:
  image: debian:12
  variables:
    ABSIM_REPO: ""          # absim's git URL (set it in the project's CI variables)
    ABSIM_REF: main
  script:
    - apt-get update && apt-get install -y git ca-certificates
    - git clone --depth 1 --branch "$ABSIM_REF" "$ABSIM_REPO" absim
    - (cd absim && scripts/install-deps && make -j2)
    - cc -shared -fPIC -O2 -Iabsim/include -o controller.so controller.c
    - absim/absim test r13h default --set abs.mode=plugin --set abs.plugin="$PWD/controller.so"
        --junit r13h.xml --json r13h.json --case-timeout 60
  artifacts:
    when: always
    reports:
      junit: r13h.xml
    paths:
      - r13h.json
