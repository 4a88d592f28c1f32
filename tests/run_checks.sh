#!/bin/sh
# Runs each "name=command" argument, reports each, and ends with "N passed, N failed".
passed=0
failed=0
for check in "$@"; do
    name=${check%%=*}
    command=${check#*=}
    echo "=== $name: $command"
    if sh -c "$command"; then
        passed=$((passed + 1))
        echo "=== PASS: $name"
    else
        failed=$((failed + 1))
        echo "=== FAIL: $name"
    fi
done
echo
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
