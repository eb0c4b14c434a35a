# Every bad input of the mscr tool: exit 2, exactly one line on stderr that starts with `mscr <cmd>: ` and names the
# bad value, nothing on stdout, and never a crash or a hang.
# Usage: bash test_cli_errors.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"


S=(--design "$OPT" --angle-deg 180)

# Flags and values.
bad shape --bogus "${S[@]}" --field-mT 45 --bogus 1
bad shape --bogus "${S[@]}" --field-mT 45 --bogus=1
bad shape --field-mT "${S[@]}" --field-mT
bad shape "--scheme: scheme 'third-order' is not one of paper, second-order" "${S[@]}" --field-mT 10 --scheme third-order
bad design "--scheme: scheme 'second order' is not one of paper, second-order" --scheme "second order"
printf 'design: [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1]\nscheme: first-order\n' >"$WORK/bad_scheme.yaml"
bad shape "scheme ('first-order') must be paper or second-order" --design-file "$WORK/bad_scheme.yaml" --field-mT 10 \
  --angle-deg 90
bad shape --field-mT "${S[@]}" --field-mT --json
bad shape --field-mT "${S[@]}" --field-mT 45 --field-mT 46
bad shape "'extra'" "${S[@]}" --field-mT 45 extra
bad shape --json "${S[@]}" --field-mT 45 --json=1
bad shape nan "${S[@]}" --field-mT nan
bad shape NaN "${S[@]}" --field-mT=NaN
bad shape inf "${S[@]}" --field-mT inf
bad shape -inf "${S[@]}" --field-mT -inf
bad shape infinity "${S[@]}" --field-mT infinity
bad shape 1e999 "${S[@]}" --field-mT 1e999
bad shape -5 "${S[@]}" --field-mT -5
bad shape 1e300 "${S[@]}" --field-mT 1e300
bad shape 45mT "${S[@]}" --field-mT 45mT
bad shape "'45 '" "${S[@]}" --field-mT "45 "
bad shape 0x2d "${S[@]}" --field-mT 0x2d
bad shape "''" "${S[@]}" --field-mT ""
bad shape abc "${S[@]}" --field-mT=abc
bad shape 81 "${S[@]}" --field-mT 81
bad shape 50 "${S[@]}" --field-mT 50 --max-field-mT 40
bad shape 1e6 "${S[@]}" --field-mT 50 --max-field-mT 1e6
bad shape -80 "${S[@]}" --field-mT 50 --max-field-mT -80
bad shape 1e9 --design "$OPT" --field-mT 45 --angle-deg 1e9
bad shape --field-mT --design "$OPT" --angle-deg 180
bad shape --angle-deg --design "$OPT" --field-mT 45

# Designs on the command line.
bad shape 0.5 --design 0.2,0.5,1 --field-mT 45 --angle-deg 180 --elements 30
bad shape 1.5 --design 0.2,1.5,1 --field-mT 45 --angle-deg 180 --elements 30
bad shape -0.1 --design 0.2,-0.1,1 --field-mT 45 --angle-deg 180 --elements 30
bad shape nan --design 0.2,nan,1 --field-mT 45 --angle-deg 180 --elements 30
bad shape inf --design 0.2,inf,1 --field-mT 45 --angle-deg 180 --elements 30
bad shape "item 2" --design 0.2,,1 --field-mT 45 --angle-deg 180 --elements 30
bad shape "item 4" --design 0.2,0,1, --field-mT 45 --angle-deg 180 --elements 30
bad shape 0.2x --design 0.2x,0,1 --field-mT 45 --angle-deg 180 --elements 30
bad shape --design --design "" --field-mT 45 --angle-deg 180
bad shape 7 --design 0,0,0,0,0,0,0 --field-mT 45 --angle-deg 180
bad shape 105 "${S[@]}" --field-mT 45 --elements 105
bad shape 0 "${S[@]}" --field-mT 45 --elements 0
bad shape -5 "${S[@]}" --field-mT 45 --elements -5
bad shape 1.5 "${S[@]}" --field-mT 45 --elements 1.5
bad shape 1000000000000 "${S[@]}" --field-mT 45 --elements 1000000000000
bad shape "--design" --field-mT 45 --angle-deg 180
bad shape "--design-file" "${S[@]}" --field-mT 45 --design-file "$SRC/config/default.yaml"

# Design files. bad_file NAME TEXT NAMED [FIELD_MT]: shape refuses the design file NAME holding TEXT (printf format),
# naming NAMED, at FIELD_MT (default 45) and 180 deg. A design's lines after the default design's fractions: D.
D='design: [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1]\n'
bad_file() {
  printf "$2" >"$WORK/$1"
  bad shape "$3" --design-file "$WORK/$1" --field-mT "${4:-45}" --angle-deg 180
}
missing="$WORK/missing.yaml"
bad shape "$missing" --design-file "$missing" --field-mT 45 --angle-deg 180
bad shape "$WORK" --design-file "$WORK" --field-mT 45 --angle-deg 180
bad_file typo.yaml "${D}lenght: 0.03\n" "typo.yaml:2: unknown key 'lenght'"
bad_file nan.yaml "${D}length: .nan\n" "nan.yaml:2"
bad_file dup.yaml "${D}elements: 100\nelements: 200\n" "dup.yaml:3: duplicate key 'elements'"
bad_file nodesign.yaml "length: 0.03\n" "missing required key 'design'"
bad_file phi.yaml "design: [0.2, 0.5, 1]\nelements: 30\n" "phi.yaml:1"
bad_file count.yaml "design: [0.2, 0, 1]\n" "voxel count 3"
bad_file max.yaml "${D}max_field: 0.05\n" 60 60
bad_file neg.yaml "${D}diameter: -0.003\n" "neg.yaml:2: diameter must be positive"
bad_file nul.yaml "${D}length: 0.03\0\n" "NUL"
bad shape "/dev/zero" --design-file /dev/zero --field-mT 45 --angle-deg 180

# contact
C=(--design "$OPT" --angle-deg 180)
bad contact "--b2-mT 30 is below --b1-mT 45" "${C[@]}" --b1-mT 45 --b2-mT 30
bad contact 90 "${C[@]}" --b1-mT 45 --b2-mT 90
bad contact nan "${C[@]}" --b1-mT nan --b2-mT 80
bad contact -1 "${C[@]}" --b1-mT -1 --b2-mT 80
bad contact --b2-mT "${C[@]}" --b1-mT 45
bad contact --b1-mT "${C[@]}" --b2-mT 80
bad contact --force-N "${C[@]}" --b1-mT 45 --b2-mT 80 --force-N 0.2

# score
bad score 90 --design "$OPT" --b2-mT 90
bad score "--b2-mT must be positive (got 0)" --design "$OPT" --b2-mT 0
bad score -0.1 --design "$OPT" --force-min-N -0.1
bad score "force min 0.5 N is above force max 0.2 N" --design "$OPT" --force-min-N 0.5 --force-max-N 0.2
bad score --force-max-N --design "$OPT" --force-max-N 0
bad score inf --design "$OPT" --force-max-N inf
bad score "$missing" --designs "$missing"
printf '%s\n# a comment\n\n0.2,0.5,1,1,1,0,1,0,1,1\n' "$OPT" >"$WORK/designs_bad.txt"
bad score "designs_bad.txt:4" --designs "$WORK/designs_bad.txt"
printf '%s\n0,0,0\n' "$OPT" >"$WORK/designs_count.txt"
bad score "designs_count.txt:2" --designs "$WORK/designs_count.txt"
printf '# nothing\n\n' >"$WORK/designs_empty.txt"
bad score "holds no design" --designs "$WORK/designs_empty.txt"
bad score "--designs" --designs "$WORK/designs_empty.txt" --design "$OPT"
bad score /dev/zero --designs /dev/zero
bad score --design

# reach
bad reach 0.012 --design "$OPT" --target-m 0.012
bad reach nan,0.02 --design "$OPT" --target-m nan,0.02
bad reach 0.01,abc --design "$OPT" --target-m 0.01,abc
bad reach 0.01,0.02,0.03,0.04 --design "$OPT" --target-m 0.01,0.02,0.03,0.04
bad reach 0.01,inf --design "$OPT" --target-m 0.01,inf
bad reach --target-m --design "$OPT"
bad reach 1e4 --design "$OPT" --target-m 0.012,0.021 --max-field-mT 1e4
bad reach "needs --map" --design "$OPT" --target-m 0.012,0.021 --map-threads 2
bad reach "needs --map" --design "$OPT" --target-m 0.012,0.021 --map-field-step-mT 4
bad reach --map-field-step-mT --design "$OPT" --target-m 0.012,0.021 --map --map-field-step-mT 90
bad reach "limit of 1000000" --design "$OPT" --target-m 0.012,0.021 --map --map-angle-step-deg 0.01 --map-field-step-mT 0.01
bad reach --map-angle-step-deg --design "$OPT" --target-m 0.012,0.021 --map --map-angle-step-deg 0
bad reach --map --design "$OPT" --target-m 0.012,0.021 --map --map
# reach in space: the target, the range of advances and the press force.
bad reach 0.01,nan,0.01 --design "$OPT" --target-m 0.01,nan,0.01
bad reach 0.01,0.01,-inf --design "$OPT" --target-m 0.01,0.01,-inf
bad reach 1e999 --design "$OPT" --target-m 0.01,0.01,1e999
bad reach 0.01,,0.01 --design "$OPT" --target-m 0.01,,0.01
bad reach "on the clamp" --design "$OPT" --target-m 0,0,0
bad reach "on the clamp" --design "$OPT" --target-m 0,0
bad reach "on the clamp" --design "$OPT" --target-m 1e-7,0,-1e-7 --advance-range-m 0,0.01
bad reach "0.02,0.01 is inverted" --design "$OPT" --target-m 0.01,0.02,0.01 --advance-range-m 0.02,0.01
bad reach "--advance-range-m must not be negative" --design "$OPT" --target-m 0.01,0.02,0.01 --advance-range-m -0.01,0.01
bad reach "got 'nan,0.01'" --design "$OPT" --target-m 0.01,0.02,0.01 --advance-range-m nan,0.01
bad reach "got '0,inf'" --design "$OPT" --target-m 0.01,0.02,0.01 --advance-range-m 0,inf
bad reach "got '0.01'" --design "$OPT" --target-m 0.01,0.02,0.01 --advance-range-m 0.01
bad reach "advance must be finite and in [0, 3] m" --design "$OPT" --target-m 0.01,0.02,0.01 --advance-range-m 0,3.5
bad reach "not both" --design "$OPT" --target-m 0.01,0.02,0.01 --advance-range-m 0,0.01 --advance-m 0.005
bad reach "--press-N must be positive (got -0.1)" --design "$OPT" --target-m 0.01,0.02,0.01 --press-N -0.1
bad reach "--press-N must be positive (got 0)" --design "$OPT" --target-m 0.01,0.02,0.01 --press-N 0
bad reach "--press-N must be a finite" --design "$OPT" --target-m 0.01,0.02,0.01 --press-N nan
bad reach "--map takes a planar target" --design "$OPT" --target-m 0.01,0.02,0.01 --map
bad reach "--map takes a planar target" --design "$OPT" --target-m 0.01,0.02 --advance-range-m 0,0.01 --map
bad reach "--map takes a planar target" --design "$OPT" --target-m 0.01,0.02 --press-N 0.1 --map
bad reach 1e4 --design "$OPT" --target-m 0.01,0.02,0.01 --max-field-mT 1e4
bad reach "--advance-range-m: the advance 3 m makes a rod of 10100 elements" --design "$OPT" --target-m 0.01,0.02,0.01 --advance-range-m 0,3

# workspace in space: the range of advances and their count.
W=(--design "$OPT" --field-step-mT 10 --angle-step-deg 10)
bad workspace "0.01,0 is inverted" "${W[@]}" --advance-range-m 0.01,0
bad workspace "--advance-range-m must not be negative" "${W[@]}" --advance-range-m -0.01,0
bad workspace "got 'inf,1'" "${W[@]}" --advance-range-m inf,1
bad workspace "got '0,nan'" "${W[@]}" --advance-range-m 0,nan
bad workspace "advance must be finite and in [0, 3] m" "${W[@]}" --advance-range-m 0,4
bad workspace "not both" "${W[@]}" --advance-range-m 0,0.01 --advance-m 0
bad workspace "--advances needs a range" "${W[@]}" --advances 3
bad workspace "--advances needs a range" "${W[@]}" --advance-range-m 0.01,0.01 --advances 3
bad workspace "--advances 1 is out of range" "${W[@]}" --advance-range-m 0,0.01 --advances 1
bad workspace "--advances 65 is out of range" "${W[@]}" --advance-range-m 0,0.01 --advances 65
bad workspace "--advances must be a positive whole number" "${W[@]}" --advance-range-m 0,0.01 --advances 2.5
bad workspace --advance-range-m "${W[@]}" --advance-range-m 0,0.01 --advance-range-m 0,0.02
bad workspace --plot "${W[@]}" --advance-range-m 0,0.01 --plot "$WORK/no-such-dir/section.svg"
bad workspace "0.01,0 is inverted" "${W[@]}" --advance-range-m 0.01,0 --plot "$WORK/refused.svg"

# force
F=(--design "$OPT" --angle-deg 120 --b1-mT 30)
bad force 0 "${F[@]}" --force-N 0
bad force -0.2 "${F[@]}" --force-N -0.2
bad force nan "${F[@]}" --force-N nan
bad force 100 --design "$OPT" --angle-deg 120 --b1-mT 100 --force-N 0.2
bad force 30 "${F[@]}" --force-N 0.2 --max-field-mT 20
bad force --force-N "${F[@]}"

# The azimuth, the advance and the shaft, on every command that builds a rod or takes a field.
for cmd in shape equilibria; do
  bad $cmd nan "${S[@]}" --field-mT 45 --azimuth-deg nan
  bad $cmd inf "${S[@]}" --field-mT 45 --azimuth-deg inf
  bad $cmd 400 "${S[@]}" --field-mT 45 --azimuth-deg 400
  bad $cmd --advance-m "${S[@]}" --field-mT 45 --advance-m nan
  bad $cmd --advance-m "${S[@]}" --field-mT 45 --advance-m inf
  bad $cmd "--advance-m must not be negative" "${S[@]}" --field-mT 45 --advance-m -0.001
  bad $cmd "advance must be finite and in [0, 3] m" "${S[@]}" --field-mT 45 --advance-m 3.5
  bad $cmd "--shaft-shear-modulus-Pa must be positive" "${S[@]}" --field-mT 45 --advance-m 0.01 --shaft-shear-modulus-Pa 0
  bad $cmd --shaft-shear-modulus-Pa "${S[@]}" --field-mT 45 --advance-m 0.01 --shaft-shear-modulus-Pa nan
  bad $cmd "1e+13 Pa" "${S[@]}" --field-mT 45 --advance-m 0.01 --shaft-shear-modulus-Pa 1e13
  bad $cmd "--shaft-diameter-m must be positive" "${S[@]}" --field-mT 45 --advance-m 0.01 --shaft-diameter-m -0.002
  bad $cmd "diameter 1 m" "${S[@]}" --field-mT 45 --advance-m 0.01 --shaft-diameter-m 1
  bad $cmd --shaft-rigid "${S[@]}" --field-mT 45 --shaft-rigid=1
done
bad shape "--elements 10000 is out of range (allowed: 1 to 2000)" "${S[@]}" --field-mT 45 --elements 10000 --advance-m 3
bad contact nan "${C[@]}" --b1-mT 45 --b2-mT 80 --azimuth-deg nan
bad contact "--advance-m must not be negative" "${C[@]}" --b1-mT 45 --b2-mT 80 --advance-m -1
bad force -inf "${F[@]}" --force-N 0.2 --azimuth-deg -inf
bad force "--shaft-diameter-m must be positive" "${F[@]}" --force-N 0.2 --shaft-diameter-m 0
bad score "--advance-m must not be negative" --design "$OPT" --advance-m -0.01
bad reach "--advance-m must not be negative" --design "$OPT" --target-m 0.012,0.021 --advance-m -0.01
bad equilibria --field-mT --design "$OPT" --angle-deg 180
bad equilibria --angle-deg --design "$OPT" --field-mT 45
bad equilibria 90 --design "$OPT" --angle-deg 180 --field-mT 90
bad_file adv.yaml "${D}advance: -0.01\n" "adv.yaml:2: advance must not be negative"
bad_file advinf.yaml "${D}advance: .inf\n" "advinf.yaml:2"
bad_file rigid.yaml "${D}shaft_rigid: yes\n" "rigid.yaml:2: shaft_rigid ('yes') must be true or false"
bad_file shaftd.yaml "${D}shaft_diameter: 0\n" "shaftd.yaml:2: shaft_diameter must be positive"
# A refused figure writes nothing.
bad shape --advance-m "${S[@]}" --field-mT 45 --advance-m -1 --svg "$WORK/refused.svg"
bad equilibria nan "${S[@]}" --field-mT 45 --azimuth-deg nan --svg "$WORK/refused.svg"
bad equilibria "--svg" "${S[@]}" --field-mT 45 --svg "$WORK/no-such-dir/eq.svg"
if [ ! -e "$WORK/refused.svg" ]; then pass; else fail "a refused command wrote its --svg file"; fi

# mscr path: rates, routes, starts and goals.
P=(--design "$OPT" --from-field-mT 50 --from-angle-deg 150)
G=(--to-field-mT 50 --to-angle-deg -150)
bad path "unknown route 'sideways'" "${P[@]}" "${G[@]}" --route sideways
bad path --max-field-rate-mT-s "${P[@]}" "${G[@]}" --max-field-rate-mT-s 0
bad path --max-field-rate-mT-s "${P[@]}" "${G[@]}" --max-field-rate-mT-s -5
bad path --max-turn-rate-deg-s "${P[@]}" "${G[@]}" --max-turn-rate-deg-s nan
bad path --max-turn-rate-deg-s "${P[@]}" "${G[@]}" --max-turn-rate-deg-s inf
bad path --max-advance-rate-m-s "${P[@]}" "${G[@]}" --max-advance-rate-m-s 0
bad path "--from-field-mT 90 mT is above the maximum field" --design "$OPT" --from-field-mT 90 --from-angle-deg 150 \
  "${G[@]}"
bad path "--to-field-mT 85 mT is above the maximum field" "${P[@]}" --to-field-mT 85 --to-angle-deg 0
bad path "--from-advance-m must not be negative" "${P[@]}" "${G[@]}" --from-advance-m -0.01
bad path "--from-advance-m: advance must be finite and in [0, 3] m" "${P[@]}" "${G[@]}" --from-advance-m 500
bad path "--from-angle-deg is required" --design "$OPT" --from-field-mT 50 "${G[@]}"
bad path "a goal is required" "${P[@]}"
bad path "a goal is required" "${P[@]}" --to-field-mT 50
bad path "not both" "${P[@]}" "${G[@]}" --to-target-m 0.01,0.02
bad path "--press-N needs --to-target-m" "${P[@]}" "${G[@]}" --press-N 0.1
bad path "--to-target-m must be" "${P[@]}" --to-target-m 0.01,nan
# The equilibria at 50 mT and 150 deg in the paper's scheme: -70.7 deg is unstable in the plane, -191.0 deg out of
# it; 10 deg is none.
bad path "not stable" "${P[@]}" "${G[@]}" --scheme paper --from-tip-angle-deg -70.728
bad path "not stable" "${P[@]}" "${G[@]}" --scheme paper --from-tip-angle-deg -190.969
bad path "not an equilibrium" "${P[@]}" "${G[@]}" --from-tip-angle-deg 10
bad path "--svg" "${P[@]}" "${G[@]}" --svg "$WORK/no-such-dir/path.svg"

# The tool itself.
run bogus
if [ "$RC" -eq 2 ] && [ "$(wc -l <"$WORK/err")" -eq 1 ] && grep -q "^mscr: .*'bogus'" "$WORK/err"; then pass
else fail "mscr bogus: exit $RC, stderr: $(cat "$WORK/err")"; fi
run
expect_rc 2 "mscr without a command"

# A flag that several commands take has one range in all of them: a force is positive and at most 1 MN, B2 positive
# and at most 1 T, threads at most 1024 (0: all cores).
design_of() { case $1 in design | certify) ;; *) echo --design "$OPT" ;; esac; }
for cmd in score plot design workspace certify; do
  for f in --force-min-N --force-max-N; do
    [ $cmd = workspace ] && [ $f = --force-max-N ] && continue
    bad $cmd "$f must be positive (got 0)" $(design_of $cmd) $f 0
    bad $cmd "$f must be positive (got -1)" $(design_of $cmd) $f -1
    bad $cmd "$f 2e6 is above the tool's limit 1e+06" $(design_of $cmd) $f 2e6
  done
done
bad force "--force-N 2e6 is above the tool's limit 1e+06" "${F[@]}" --force-N 2e6
bad path "--press-N 2e6 is above the tool's limit 1e+06" --design "$OPT" --from-field-mT 1 --from-angle-deg 1 --press-N 2e6
for cmd in contact score plot design certify; do
  bad $cmd "--b2-mT must be positive (got 0)" $(design_of $cmd) --b2-mT 0
  bad $cmd "--b2-mT 1001 is above the tool's limit 1000" $(design_of $cmd) --b2-mT 1001
done
for cmd in design workspace certify; do
  bad $cmd "--threads 1025 is out of range (allowed: 0 to 1024)" $(design_of $cmd) --threads 1025
done

finish
