# Example .github/workflows/absim-r13h.yml: a controller (controller.c in
# your repository, against absim's include/absim/controller.h) through
# absim's R13-H procedure on every push; the JUnit report is kept as an
# artifact (any JUnit viewer action can show it).  absim test exits 4 on a
# FAIL or INVALID check, which fails the job after the report is written.
name: absim r13h
on: [push, pull_request]
jobs:
  r13h:
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - uses: actions/checkout@v4
      - name: absim
        run: |
          apt-get update && apt-get install -y git ca-certificates
          git clone --depth 1 "$ABSIM_REPO" absim
          cd absim && scripts/install-deps && make -j2
        env:
          ABSIM_REPO: ${{ vars.ABSIM_REPO }}
      - name: plugin
        run: cc -shared -fPIC -O2 -Iabsim/include -o controller.so controller.c
      - name: r13h
        run: |
          absim/absim test r13h default --set abs.mode=plugin \
            --set abs.plugin="$PWD/controller.so" \
            --junit r13h.xml --json r13h.json --case-timeout 60
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: absim-r13h
          path: |
            r13h.xml
            r13h.json
