# A fake engine whose module "high" includes "low" without declaring it (check_module_deps.cmake
# must fail on it).
foreach(module low high)
endforeach()
