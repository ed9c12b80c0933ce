#!/usr/bin/env python3
"""Runs every test of a ctest label under each of compute-sanitizer's tools.

Each test (its command, environment and working directory as ctest lists them, `ctest
--show-only=json-v1`) runs under `compute-sanitizer --tool TOOL`, several at a time. A
run passes where the test itself passes (or skips with its skip code) and the tool
reports no error. Prints a line per tool with its counts and every run that did not
pass, and writes each run's output to OUTDIR/TOOL/TEST.log.

The device-fault tests (DeviceFaults.*) make CUDA calls fail on purpose, so their runs
leave the CUDA API errors out of the report (--report-api-errors no); every other run
reports them, and the library's own check of each call fails the test anyway.

A run that does not pass prints its test's own failure lines too, so that the summary
says what failed where the logs cannot be read. --budget S starts no run after S
seconds: the runs left out are counted as "not run (budget)", and the exit status is 1.

Every tool's runs share one pool, the longest tests first by the times of ctest's last
run in BUILD (Testing/Temporary/CTestCostData.txt; tests it has no time for go first), so
that the few long tests overlap the many short ones and the tools take about the sum of
their work over the jobs rather than each the longest test.

Usage: sanitize_tests.py BUILD OUTDIR [--label gpu] [--tools memcheck,racecheck,...]
       [--jobs N] [--timeout S] [--regex PATTERN] [--budget S]
"""
import argparse
import concurrent.futures
import json
import os
import re
import subprocess
import sys
import time

TOOLS = ('memcheck', 'racecheck', 'synccheck', 'initcheck')
SUMMARY = re.compile(r'========= (ERROR|RACECHECK) SUMMARY: (\d+) (errors?|hazards?)')
# A test's own account of a failure: GoogleTest's and the tests' messages.
FAILURE = re.compile(r'Failure|Expected|Which is|Value of|error|Error')


def tests_of(build, label, regex):
    """The tests of `label` (and `regex`, where given) with what ctest runs them with."""
    cmd = ['ctest', '--show-only=json-v1', '-L', label] + (['-R', regex] if regex else [])
    listing = json.loads(subprocess.run(cmd, cwd=build, check=True, stdout=subprocess.PIPE, text=True).stdout)
    tests = []
    for t in listing['tests']:
        props = {p['name']: p['value'] for p in t.get('properties', [])}
        if 'command' not in t or props.get('DISABLED'):
            continue
        env = dict(os.environ)
        for kv in props.get('ENVIRONMENT', []):
            key, _, value = kv.partition('=')
            env[key] = value
        tests.append({'name': t['name'], 'command': t['command'], 'env': env,
                      'cwd': props.get('WORKING_DIRECTORY', build),
                      'skip_code': props.get('SKIP_RETURN_CODE'),
                      'skip_regex': props.get('SKIP_REGULAR_EXPRESSION', [])})
    return tests


def last_times(build):
    """Each test's time in ctest's last run in `build`, as ctest keeps it for -j's order."""
    times = {}
    try:
        with open(os.path.join(build, 'Testing', 'Temporary', 'CTestCostData.txt')) as f:
            for line in f:
                if line.startswith('---'):
                    break  # the failed tests of the last run follow
                fields = line.split()
                if len(fields) == 3:
                    times[fields[0]] = float(fields[2])
    except OSError:
        pass
    return times


def failure_lines(text, limit=12):
    """The lines of a run's output that say what failed, the sanitizer's own left out."""
    lines = [l for l in text.splitlines() if FAILURE.search(l) and not l.startswith('=========')]
    return lines[:limit]


def run(test, tool, out, timeout):
    """One test under one tool: (outcome, errors, seconds, failure lines), its output in a log."""
    cmd = ['compute-sanitizer', '--tool', tool, '--error-exitcode', '99']
    if test['name'].startswith('DeviceFaults.'):
        cmd += ['--report-api-errors', 'no']
    cmd += test['command']
    start = time.time()
    try:
        p = subprocess.run(cmd, cwd=test['cwd'], env=test['env'], timeout=timeout,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors='replace')
        text, code = p.stdout, p.returncode
    except subprocess.TimeoutExpired as e:
        text, code = (e.stdout or b'').decode(errors='replace') if isinstance(e.stdout, bytes) else (e.stdout or ''), None
    seconds = time.time() - start
    with open(os.path.join(out, tool, test['name'] + '.log'), 'w') as f:
        f.write(' '.join(cmd) + '\n' + text)
    found = [int(m.group(2)) for m in SUMMARY.finditer(text)]
    errors = sum(found)
    why = failure_lines(text)
    if code is None:
        return 'timeout', errors, seconds, why
    if errors or code == 99:
        return 'errors', errors, seconds, why
    if not found:
        return 'no summary', 0, seconds, why
    if code == 0:
        skipped = any(re.search(rx, text) for rx in test['skip_regex'])
        return ('skipped' if skipped else 'passed'), 0, seconds, []
    if test['skip_code'] is not None and code == int(test['skip_code']):
        return 'skipped', 0, seconds, []
    return 'failed (exit %d)' % code, 0, seconds, why


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('build')
    ap.add_argument('out')
    ap.add_argument('--label', default='gpu')
    ap.add_argument('--tools', default=','.join(TOOLS))
    ap.add_argument('--jobs', type=int, default=8)
    ap.add_argument('--timeout', type=float, default=600)
    ap.add_argument('--regex', default=None)
    ap.add_argument('--budget', type=float, default=None, help='seconds after which no run starts')
    args = ap.parse_args()
    deadline = time.time() + args.budget if args.budget else None

    def run_in_budget(test, tool):
        if deadline is not None and time.time() > deadline:
            return test['name'], 'not run (budget)', 0, 0.0, []
        return (test['name'],) + run(test, tool, args.out, args.timeout)

    build = os.path.abspath(args.build)
    tests = tests_of(build, args.label, args.regex)
    tools = args.tools.split(',')
    for tool in tools:
        os.makedirs(os.path.join(args.out, tool), exist_ok=True)
    times = last_times(build)
    order = sorted(tests, key=lambda t: -times.get(t['name'], float('inf')))
    runs = [(tool, t) for t in order for tool in tools]
    start = time.time()
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda r: (r[0],) + run_in_budget(r[1], r[0]), runs))
    print('%d tools over %d tests, %d at a time, longest first: %.0f s' % (
        len(tools), len(tests), args.jobs, time.time() - start), flush=True)
    all_passed = True
    for tool in tools:
        mine = [r[1:] for r in results if r[0] == tool]
        counts = {}
        for _, outcome, _, _, _ in mine:
            counts[outcome] = counts.get(outcome, 0) + 1
        errors = sum(r[2] for r in mine)
        print('%s: %d tests, %s, %d errors reported, %.0f s of runs' % (
            tool, len(mine), ', '.join('%d %s' % (n, k) for k, n in sorted(counts.items())), errors,
            sum(r[3] for r in mine)), flush=True)
        left = [name for name, outcome, _, _, _ in mine if outcome == 'not run (budget)']
        if left:
            # As a --regex that runs them.
            print('  not run: ^(%s)$' % '|'.join(re.escape(n) for n in left), flush=True)
        for name, outcome, n, seconds, why in mine:
            if outcome not in ('passed', 'skipped'):
                all_passed = False
                if outcome != 'not run (budget)':
                    print('  %s: %s (%d errors, %.0f s)' % (name, outcome, n, seconds), flush=True)
                for line in why:
                    print('    ' + line.strip()[:160], flush=True)
    return 0 if all_passed else 1


if __name__ == '__main__':
    sys.exit(main())
