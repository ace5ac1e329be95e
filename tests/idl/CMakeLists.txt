ptg_test(idl_reflect_gen_test SOURCES reflect_gen_test.cpp DEPS ptg_process LABELS "msgs")
target_compile_definitions(idl_reflect_gen_test PRIVATE
                           PTG_REFLECT_GEN="$<TARGET_FILE:ptg_reflect_gen>")
add_dependencies(idl_reflect_gen_test ptg_reflect_gen)
