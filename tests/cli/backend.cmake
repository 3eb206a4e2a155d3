# The format backends from the command line (docs/io.md, "Backends"): a phm whose modules cannot be
# found fails on a .mat file with one `phm: error:` line naming the format, the module and the folders
# searched, and leaves no output, while CSV still works; a copied tree <prefix>/bin/phm +
# <prefix>/lib/phm/ finds its modules beside it (relocatable); `phm --version` says which load.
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
phm_run(features --in "${mat}" --column X097_DE_time --fs 12000 --window 64 --hop 64 --out f.csv)
phm_check_error("missing module"
  "cwru_like\\.mat: reading MATLAB \\.mat files \\(\\.mat\\): the backend module libphm_io_mat\\.so was not found or refused; searched: ${dir}/empty \\(no libphm_io_mat\\.so\\) \\(set PHM_BACKEND_PATH")
if(EXISTS "${dir}/f.csv")
  message(FATAL_ERROR "missing module: f.csv was written")
endif()
no_temporaries("missing module")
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
             "\\.wav/\\.flac: libphm_io_sound\\.so \\(libsndfile-[0-9.]+\\) from ${tree}/lib/phm")
  if(NOT out MATCHES "${line}")
    message(FATAL_ERROR "--version does not say '${line}': ${out}")
  endif()
endforeach()
phm_ok("mat through the moved modules" features --in "${mat}" --column X097_DE_time --fs 12000 --window 64 --hop 64
       --out f.csv)
if(NOT EXISTS "${dir}/f.csv")
  message(FATAL_ERROR "mat through the moved modules: no f.csv")
endif()
