cmake_minimum_required(VERSION 3.22)  # script mode
# Hostile-input row 7 (docs/error_handling.md): Ctrl-C while the report's figures are rendered stops
# the command with exit 130, one error line, no report folder and no temporaries (std::system used
# to ignore SIGINT while gnuplot ran, and the run ended with exit 0 and "gnuplot failed: "). A
# stand-in gnuplot on PATH records its pid and sleeps, so the interrupt lands inside gnuplot
# deterministically; like Ctrl-C, SIGINT goes to both phm and gnuplot.
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")

file(MAKE_DIRECTORY "${dir}/bin")
file(WRITE "${dir}/bin/gnuplot" "#!/bin/sh\necho $$ > \"${dir}/gnuplot.pid\"\nexec sleep 60\n")
file(CHMOD "${dir}/bin/gnuplot" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)

# perl restores the default SIGINT disposition that sh's background jobs start without
# (hostile.cmake, #6).
file(WRITE "${dir}/interrupt.sh" [=[
PATH="$2/bin:$PATH"; export PATH
perl -e '$SIG{INT} = q(DEFAULT); exec @ARGV' "$1" reproduce --config "$3" --out report --quiet &
pid=$!
i=0
while [ ! -s gnuplot.pid ] && [ $i -lt 1200 ]; do sleep 0.1; i=$((i + 1)); done
if [ ! -s gnuplot.pid ]; then echo "gnuplot never started"; kill -KILL $pid; exit 0; fi
kill -INT $pid "$(cat gnuplot.pid)"
wait $pid
echo rc=$?
]=])
execute_process(COMMAND sh interrupt.sh "${PHM}" "${dir}" "${CONFIG}"
                WORKING_DIRECTORY "${dir}" OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT out MATCHES "rc=130")
  message(FATAL_ERROR "SIGINT inside gnuplot: expected exit 130, got '${out}', stderr '${err}'")
endif()
string(STRIP "${err}" err)
if(NOT err MATCHES "^phm: error: interrupted by SIGINT[^\n]*$")
  message(FATAL_ERROR "SIGINT inside gnuplot: expected one 'phm: error: interrupted by SIGINT' line, got '${err}'")
endif()
if(EXISTS "${dir}/report")
  message(FATAL_ERROR "SIGINT inside gnuplot: the interrupted run left its report folder")
endif()
no_temporaries(sigint_gnuplot)
