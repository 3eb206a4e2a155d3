# The format backends from the command line (docs/io.md, "Backends"): a phm whose modules cannot be
# found fails on a .mat (and an .npz) file with one `phm: error:` line naming the format, the module and the folders
# searched, and leaves no output, while CSV still works; a copied tree <prefix>/bin/phm +
# <prefix>/lib/phm/ finds its modules beside it (relocatable); `phm --version` says which load; a CSV
# run opens no libzip, an .npz run opens it through the module (LD_DEBUG=files).
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")
set(tree "${dir}/moved")
file(MAKE_DIRECTORY "${tree}/bin" "${dir}/empty")
file(COPY "${PHM}" DESTINATION "${tree}/bin")
get_filename_component(name "${PHM}" NAME)
set(PHM "${tree}/bin/${name}")
set(mat "${DATA}/io/cwru_like.mat")

# No module anywhere: PHM_BACKEND_PATH is an empty folder and the built-in folders are skipped.
set(ENV{PHM_BACKEND_PATH} "${dir}/empty")
set(ENV{PHM_BACKEND_PATH_ONLY} "1")
phm_fails("missing module"
  "cwru_like\\.mat: reading MATLAB \\.mat files \\(\\.mat\\): the backend module libphm_io_mat\\.so was not found or refused; searched: ${dir}/empty \\(no libphm_io_mat\\.so\\) \\(set PHM_BACKEND_PATH"
  f.csv features --in "${mat}" --column X097_DE_time --fs 12000 --window 64 --hop 64 --out f.csv)
no_temporaries("missing module")
phm_fails("missing npz module"
  "arrays\\.npz: reading NumPy \\.npz archives \\(\\.npz\\): the backend module libphm_io_npz\\.so was not found or refused; searched: ${dir}/empty \\(no libphm_io_npz\\.so\\) \\(set PHM_BACKEND_PATH"
  n.csv features --in "${DATA}/io/arrays.npz" --column x --fs 1000 --window 8 --hop 8 --out n.csv)
file(WRITE "${dir}/x.csv" "t,x\n0,1\n0.001,2\n0.002,3\n0.003,4\n")
phm_ok("csv without modules" features --in x.csv --column x --fs 1000 --window 2 --hop 2 --out g.csv)
phm_ok("version without modules" --version)
if(NOT out MATCHES "\\.mat: not available: the backend module libphm_io_mat\\.so was not found")
  message(FATAL_ERROR "--version without modules: ${out}")
endif()

# The modules beside the copied tree are found relative to the binary, before any other folder.
unset(ENV{PHM_BACKEND_PATH})
unset(ENV{PHM_BACKEND_PATH_ONLY})
file(GLOB modules "${MODULES}/libphm_io_*.so")
file(COPY ${modules} DESTINATION "${tree}/lib/phm")
phm_ok("version with modules" --version)
foreach(line "\\.mat: libphm_io_mat\\.so \\(libmatio [0-9.]+\\) from ${tree}/lib/phm"
             "\\.h5/\\.hdf5: libphm_io_hdf5\\.so \\(libhdf5 [0-9.]+\\) from ${tree}/lib/phm"
             "\\.wav/\\.flac: libphm_io_sound\\.so \\(libsndfile-[0-9.]+\\) from ${tree}/lib/phm"
             "\\.npz: libphm_io_npz\\.so \\(libzip [0-9.]+\\) from ${tree}/lib/phm")
  if(NOT out MATCHES "${line}")
    message(FATAL_ERROR "--version does not say '${line}': ${out}")
  endif()
endforeach()
phm_ok("mat through the moved modules" features --in "${mat}" --column X097_DE_time --fs 12000 --window 64 --hop 64
       --out f.csv)
if(NOT EXISTS "${dir}/f.csv")
  message(FATAL_ERROR "mat through the moved modules: no f.csv")
endif()

# libzip (and its libbz2, libcrypto) is opened only with the first .npz: the dynamic loader's log.
set(ENV{LD_DEBUG} "files")
phm_ok("csv maps no libzip" features --in x.csv --column x --fs 1000 --window 2 --hop 2 --out g.csv)
if(NOT err MATCHES "file=libfftw3" OR err MATCHES "file=[^ ]*(libzip|libbz2|libcrypto|libphm_io_npz)")
  message(FATAL_ERROR "a CSV run opened libzip, or no loader log: ${err}")
endif()
phm_ok("npz through the moved module" features --in "${DATA}/io/arrays.npz" --column x --fs 1000 --window 8 --hop 8
       --out n.csv)
if(NOT err MATCHES "file=${tree}/lib/phm/libphm_io_npz\\.so" OR NOT err MATCHES "file=libzip\\.so")
  message(FATAL_ERROR "an .npz run did not open the moved tree's module and libzip: ${err}")
endif()
unset(ENV{LD_DEBUG})
file(STRINGS "${dir}/n.csv" rows)
list(LENGTH rows n)
if(NOT n EQUAL 9)  # a header and 64 / 8 windows
  message(FATAL_ERROR "npz through the moved module: n.csv has ${n} lines")
endif()
