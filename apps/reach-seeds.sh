#!/usr/bin/env bash
# The 20-seed table of docs/reach.md: hvs-servo over seeds 1..N for one law, every other option passed through;
# prints one line per seed and the summary (converged count with its 95 % Wilson interval, median final errors,
# peak speeds, efficiency against the Cramer-Rao bound of apps/studies/bound_study when given with --bound T_MM,R_DEG;
# for Reach and PBVS also the iterations, the time (iterations x 0.04 s), the task's own predicted 1 sigma at the end,
# and the summary's median time and the runs whose final error is within 3 times that sigma); with occlusions (--hide)
# also whether the task reported the goal reached, the frames with a dot hidden and the frames each dot was hidden, and
# in the summary the runs reported reached (and of those, not converged: false) and each count of frames hidden. A
# run whose task arrived at its goal without confirming it (stage arrived) is marked `arrived` after its sigmas, and the
# summary counts them (and those within the tolerance).
#   [FIRST_SEED=1] apps/reach-seeds.sh BUILD_DIR LAW SEEDS [--bound T_MM,R_DEG] [hvs-servo options...]
# Writes nothing (hvs-servo runs without --output).
set -euo pipefail
build=$1 law=$2 seeds=$3
shift 3
bound=""
if [[ ${1:-} == --bound ]]; then bound=$2; shift 2; fi
first=${FIRST_SEED:-1}
for ((k = first; k < first + seeds; ++k)); do
  "$build/apps/hvs-servo/hvs-servo" --law "$law" --seed "$k" "$@" |
    awk -v k="$k" '/^status/ {st=$2; for (i=1;i<=NF;++i) if ($i=="after") n=$(i+1)}
                   /^final:/ {t=$3; r=$6; for (i=1;i<=NF;++i) {if ($i=="|v|") v=$(i+1); if ($i=="|w|") w=$(i+1)}}
                   /^status/ {rep=($0 ~ /\(the task reported the goal reached/) ? "reached" : ($0 ~ /\(the task arrived at/) ? "arrived" : "-"}
                   /^reach:/ {for (i=1;i<=NF;++i) if ($i=="sigma") {pt=$(i+1); pr=$(i+3)}}
                   /^occlusions:/ {occ=$0; sub(/.*reported them\): /, "", occ); split(occ, o, "; frames with a dot hidden ")}
                   END {if (occ != "") print k, st, t, r, v, w, n, n*0.04, (pt != "" ? pt : "-"), (pr != "" ? pr : "-"), rep, o[2], o[1]
                        else if (pt != "") print k, st, t, r, v, w, n, n*0.04, pt, pr (rep == "arrived" ? " arrived" : "")
                        else print k, st, t, r, v, w}'
done | awk -v law="$law" -v bound="$bound" '
  {print; n++; if ($2=="converged") c++; t[n]=$3; r[n]=$4; if ($5>pv) pv=$5; if ($6>pw) pw=$6
   if (NF >= 10 && $9 != "-") {tt[n]=$8; if ($3 <= 3*$9 && $4 <= 3*$10) cov++}
   if ($11 == "arrived") {ar++; if ($2 == "converged") arc++}
   if (NF >= 13) {occ++; if ($11=="reached") {rr++; if ($2!="converged") fr++}; h=""; for (i=13;i<=NF;++i) h=h (i>13?",":"") $i
                  if (!(h in hs)) hl=hl (hl==""?"":"; ") h; hs[h]++; pf[$12]++}}
  function median(a, n,   i, j, x) {for (i=2;i<=n;++i) {x=a[i]; for (j=i-1;j>=1 && a[j]>x;--j) a[j+1]=a[j]; a[j+1]=x}
                                    return n%2 ? a[(n+1)/2] : (a[n/2]+a[n/2+1])/2}
  END {mt=median(t, n); mr=median(r, n);
       z=1.959963984540054; p=c/n; d=1+z*z/n; m=(p+z*z/(2*n))/d; h=z*sqrt(p*(1-p)/n+z*z/(4*n*n))/d
       printf "%s: converged %d/%d [%.2f, %.2f] (95 %% Wilson), median t_err %.4g mm, r_err %.4g deg, peak |v| %.4g m/s, |w| %.4g deg/s", law, c, n, m-h, m+h, mt, mr, pv, pw
       if (bound != "") {split(bound, b, ","); printf ", efficiency %.3g (t), %.3g (r)", mt/b[1], mr/b[2]}
       if (length(tt) == n) printf ", median time %.4g s, within 3 sigma %d/%d", median(tt, n), cov, n
       if (ar > 0) printf ", arrived (not confirmed) %d/%d (within the tolerance %d)", ar, n, arc
       if (occ == n) {printf ", reported reached %d/%d (false %d), frames hidden per dot", rr, n, fr
                      m=split(hl, hk, "; "); for (i=1;i<=m;++i) printf "%s %s in %d", (i>1?";":""), hk[i], hs[hk[i]]}
       printf "\n"}'
