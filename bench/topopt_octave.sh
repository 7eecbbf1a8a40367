#!/usr/bin/env bash
# Times the reference MATLAB/Octave code of Andreassen et al. 2011 ("Efficient topology
# optimization in MATLAB using 88 lines of code", top88) beside `fabsynth topopt --preset mbb`
# on the same MBB problems. The Octave program is written into a temporary directory from the
# paper's published algorithm (it is not shipped in the repository).
#   bench/topopt_octave.sh [FABSYNTH_BINARY]    (installs octave with apt-get if missing)
# Output: one line per case: size, filter, iterations, final compliance and s/iteration for
# both codes. Set CASES="60 20 1.5 1 0" etc. (nelx nely rmin ft max_iter; max_iter 0 = until
# converged) to choose the cases.
set -euo pipefail
bin=${1:-build/fabsynth}
if ! command -v octave-cli >/dev/null; then
  apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends octave >/dev/null
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# top88 as published, with a max_iter argument and timing added, printing nothing per iteration.
cat > "$tmp/top88b.m" <<'OCT'
function top88b(nelx,nely,volfrac,penal,rmin,ft,maxit)
E0 = 1; Emin = 1e-9; nu = 0.3;
t0 = tic;
A11 = [12  3 -6 -3;  3 12  3  0; -6  3 12 -3; -3  0 -3 12];
A12 = [-6 -3  0  3; -3 -6 -3 -6;  0 -3 -6  3;  3 -6  3 -6];
B11 = [-4  3 -2  9;  3 -4 -9  4; -2 -9 -4 -3;  9  4 -3 -4];
B12 = [ 2 -3  4 -9; -3  2  9 -2;  4  9  2  3; -9 -2  3  2];
KE = 1/(1-nu^2)/24*([A11 A12;A12' A11]+nu*[B11 B12;B12' B11]);
nodenrs = reshape(1:(1+nelx)*(1+nely),1+nely,1+nelx);
edofVec = reshape(2*nodenrs(1:end-1,1:end-1)+1,nelx*nely,1);
edofMat = repmat(edofVec,1,8)+repmat([0 1 2*nely+[2 3 0 1] -2 -1],nelx*nely,1);
iK = reshape(kron(edofMat,ones(8,1))',64*nelx*nely,1);
jK = reshape(kron(edofMat,ones(1,8))',64*nelx*nely,1);
F = sparse(2,1,-1,2*(nely+1)*(nelx+1),1);
U = zeros(2*(nely+1)*(nelx+1),1);
fixeddofs = union(1:2:2*(nely+1),2*(nelx+1)*(nely+1));
alldofs = 1:2*(nely+1)*(nelx+1);
freedofs = setdiff(alldofs,fixeddofs);
iH = ones(nelx*nely*(2*(ceil(rmin)-1)+1)^2,1);
jH = ones(size(iH)); sH = zeros(size(iH)); k = 0;
for i1 = 1:nelx
  for j1 = 1:nely
    e1 = (i1-1)*nely+j1;
    for i2 = max(i1-(ceil(rmin)-1),1):min(i1+(ceil(rmin)-1),nelx)
      for j2 = max(j1-(ceil(rmin)-1),1):min(j1+(ceil(rmin)-1),nely)
        e2 = (i2-1)*nely+j2; k = k+1;
        iH(k) = e1; jH(k) = e2; sH(k) = max(0,rmin-sqrt((i1-i2)^2+(j1-j2)^2));
      end
    end
  end
end
H = sparse(iH,jH,sH); Hs = sum(H,2);
x = repmat(volfrac,nely,nelx); xPhys = x; loop = 0; change = 1;
tsetup = toc(t0); t1 = tic; cpu1 = cputime; tsolve = 0;
while change > 0.01 && (maxit == 0 || loop < maxit)
  loop = loop + 1;
  sK = reshape(KE(:)*(Emin+xPhys(:)'.^penal*(E0-Emin)),64*nelx*nely,1);
  K = sparse(iK,jK,sK); K = (K+K')/2;
  ts = tic; U(freedofs) = K(freedofs,freedofs)\F(freedofs); tsolve = tsolve + toc(ts);
  ce = reshape(sum((U(edofMat)*KE).*U(edofMat),2),nely,nelx);
  c = sum(sum((Emin+xPhys.^penal*(E0-Emin)).*ce));
  dc = -penal*(E0-Emin)*xPhys.^(penal-1).*ce; dv = ones(nely,nelx);
  if ft == 1
    dc(:) = H*(x(:).*dc(:))./Hs./max(1e-3,x(:));
  elseif ft == 2
    dc(:) = H*(dc(:)./Hs); dv(:) = H*(dv(:)./Hs);
  end
  l1 = 0; l2 = 1e9; move = 0.2;
  while (l2-l1)/(l1+l2) > 1e-3
    lmid = 0.5*(l2+l1);
    xnew = max(0,max(x-move,min(1,min(x+move,x.*sqrt(-dc./dv/lmid)))));
    if ft == 1
      xPhys = xnew;
    elseif ft == 2
      xPhys(:) = (H*xnew(:))./Hs;
    end
    if sum(xPhys(:)) > volfrac*nelx*nely, l1 = lmid; else l2 = lmid; end
  end
  change = max(abs(xnew(:)-x(:)));
  x = xnew;
  if loop == 1, c1 = c; end
end
titer = toc(t1) / loop; citer = (cputime - cpu1) / loop;
printf('octave   %4dx%-4d ft=%d rmin=%.1f  it=%4d  c=%.4f  c1=%.4f  wall %.4f s/it  cpu %.4f s/it (solve %.0f%%)  setup %.3f s\n', ...
       nelx, nely, ft, rmin, loop, c, c1, titer, citer, 100*tsolve/toc(t1), tsetup);
end
OCT

cases=${CASES:-"60 20 1.5 1 0
60 20 1.5 2 0
150 50 2 2 20
300 100 4 2 10"}
echo "BLAS: $(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3); load: $(cut -d' ' -f1-3 /proc/loadavg)"
while read -r nx ny rmin ft maxit; do
  [ -z "$nx" ] && continue
  # (Octave 7 prints a harmless "ignoring const execution_exception" at exit; drop it.)
  (cd "$tmp" && octave-cli --no-gui --quiet --eval "top88b($nx,$ny,0.5,3,$rmin,$ft,$maxit)" 2>&1) |
    grep -v "ignoring const execution_exception"
  filter=$([ "$ft" = 1 ] && echo sensitivity || echo density)
  extra=()
  [ "$maxit" != 0 ] && extra=(--max-iter "$maxit")
  "$bin" topopt --quiet --preset mbb --nelx "$nx" --nely "$ny" --volfrac 0.5 --penal 3 --rmin "$rmin" \
    --filter "$filter" "${extra[@]}" --report "$tmp/r.json" -o "$tmp/out" >/dev/null
  python3 - "$tmp/r.json" "$nx" "$ny" "$ft" "$rmin" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); nx, ny, ft, rmin = sys.argv[2:6]
it = r["iterations"]; s = r["seconds"]
print("fabsynth %4sx%-4s ft=%s rmin=%.1f  it=%4d  c=%.4f  c1=%.4f  wall %.4f s/it  cpu %.4f s/it  setup %.3f s"
      % (nx, ny, ft, float(rmin), it, r["compliance"], r["first_compliance"], s["per_iteration"],
         s["cpu_optimize"] / it, s["setup"]))
PY
done <<< "$cases"
