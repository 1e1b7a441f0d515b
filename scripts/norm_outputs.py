#!/usr/bin/env python3
"""norm_outputs.py FILE: FILE with its wall-clock timings masked, for `scripts/same_outputs.sh`.

JSON lines lose every key that names a time (`*_ms*`, `wall`, `t_test`, `wilcoxon`,
`time_ratio`, `timing`, `vs_first`, `cpu`) and are printed with sorted keys. Text loses the
`mean ± sd` of timings (3 or 4 decimals), the lines of timing statistics (t-tests, Wilcoxon,
time ratios), the `time/ms` and `total ms` columns and `scen`'s throughput line; runs of spaces
and of dashes are folded, since column widths follow the timings' widths.
"""
import json, re, sys
TIME_KEY = re.compile(r'(^|_)ms($|_)|wall|t_test|wilcoxon|time_ratio|timing|vs_first|cpu|seconds_per|elapsed')
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in sorted(v.items()) if not TIME_KEY.search(k)}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
path = sys.argv[1]
text = open(path, encoding='utf-8', errors='replace').read()
if path.endswith('.json'):
    out = []
    for line in text.splitlines():
        try:
            out.append(json.dumps(strip(json.loads(line)), indent=1, sort_keys=True))
        except ValueError:
            out.append(line)
    print('\n'.join(out)); sys.exit()
last_header = ''
for line in text.splitlines():
    line = re.sub(r'\d+\.\d{3,4} ± \d+\.\d{3,4}', 'T±T', line)
    if re.search(r'\bt = .*dof|W\+ =|time ratio', line):
        line = '<timing statistics line>'
    line = re.sub(r'[\d.]+ ms planning in all, [\d.]+ us per query, [\d.]+ M expansions/s', '<timing>', line)
    line = re.sub(r'(in) [\d.]+ s(; open)', r'\1 T s\2', line)
    if re.match(r'\S.*  \S', line) and ('time/ms' in line or 'total ms' in line):
        last_header = line
    elif line.strip() == '' or line.startswith('=='):
        last_header = ''
    elif last_header and not line.startswith('-'):
        if last_header.rstrip().endswith('time/ms'):
            line = re.sub(r'\s[\d.]+$', ' T', line)
        if 'total ms' in last_header:
            line = re.sub(r'(\s+)[\d.]+(\s+)[\d.]+(\s+)[\d.]+(\s+\d+)$', r'\1T\2T\3T\4', line)
    # Column widths follow the timings' widths.
    line = re.sub(r'-{3,}', '---', re.sub(r' +', ' ', line))
    print(line)
