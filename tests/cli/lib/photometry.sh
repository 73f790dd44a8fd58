# Photometric files that the shell tests write (sourced; not a test of its own).

# write_isotropic_ies FILE: an isotropic source, 79.577 cd = 1000 lm (IES LM-63-2002,
# TILT=NONE, relative photometry).
write_isotropic_ies() {
  mkdir -p "$(dirname "$1")"
  cat > "$1" <<'IES'
IESNA:LM-63-2002
[TEST] isotropic test source
TILT=NONE
1 1000 1 3 1 1 2 0 0 0
1 1 0
0 90 180
0
79.577 79.577 79.577
IES
}
