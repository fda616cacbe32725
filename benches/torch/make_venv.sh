#!/usr/bin/env bash
# Creates the PyTorch venv for the side-by-side benchmark (benches/torch/README.md). Not part of
# CI: the install is several GB.
#
# Only PyPI is reachable from the project's machines, and PyPI's Linux x86_64 torch wheel is the
# CUDA build: `pip install --no-deps torch` installs, but `import torch` then fails
# (libtorch.so links libtorch_cuda.so, which needs libcudart.so.13, libcublas.so.13, libcudnn.so.9,
# ... from the nvidia-* wheels), and PyPI has no CPU-only torch wheel. So this installs torch with
# its dependencies; the GPU libraries are simply never loaded by the CPU runs.
#
# Environment: LIRANET_TORCH_VENV (default ~/.cache/liranet/torch-venv), PYTHON (default python3),
# LIRANET_TORCH_SPEC (default "torch", e.g. "torch==2.15.0").
set -euo pipefail
VENV="${LIRANET_TORCH_VENV:-$HOME/.cache/liranet/torch-venv}"
PY="${PYTHON:-python3}"
SPEC="${LIRANET_TORCH_SPEC:-torch}"

check() {
    "$VENV/bin/python" - <<'PYEOF'
import numpy, torch
x = torch.ones(2, 3)
assert float(x.sum()) == 6.0
print(f"torch {torch.__version__}, numpy {numpy.__version__}, mkldnn {torch.backends.mkldnn.is_available()}")
PYEOF
}

if [ -x "$VENV/bin/python" ] && check 2>/dev/null; then
    echo "make_venv: $VENV is ready"
    exit 0
fi
echo "make_venv: creating $VENV with $($PY --version) and installing $SPEC from PyPI"
mkdir -p "$(dirname "$VENV")"
"$PY" -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --upgrade pip
"$VENV/bin/python" -m pip install --no-cache-dir "$SPEC" numpy
check
echo "make_venv: $(du -sh "$VENV" | cut -f1) in $VENV"
