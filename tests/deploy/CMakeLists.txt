# The Debian package installed into a clean Debian 12 root (root and debootstrap; skipped
# otherwise): the binaries run from their run-time dependencies, the demo graph runs, the unit
# verifies, and a purge leaves nothing.
add_test(NAME package_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(package_test PROPERTIES LABELS "tools;deploy" TIMEOUT 900
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# `ptgraph deploy ... plan` on the demo graph, its Ansible files checked by ansible-inventory and
# ansible-playbook --syntax-check (skipped without ansible-core), and its refusals.
add_test(NAME deploy_plan_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy_plan_test.sh $<TARGET_FILE:ptgraph>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_plan_test PROPERTIES LABELS "tools;deploy" TIMEOUT 300
                     SKIP_RETURN_CODE 77)
# `ptgraph deploy` push, up, restart, status, logs, rollout (a failing one rolled back), down
# and its refusals, over ssh onto three network-namespace machines with roots and sshds of
# their own (root, debootstrap and ansible-core; skipped otherwise).
add_test(NAME deploy_ssh_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy_ssh_test.sh $<TARGET_FILE:ptgraph>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(deploy_ssh_test PROPERTIES LABELS "tools;deploy" TIMEOUT 1200
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# Faults on a deployed rig, one run each (a link cut and healed, a host killed, 1% loss, a
# 10 Mbit/s cap, the master restarted) against a run without faults, on the same machines
# (root; skipped otherwise).
add_test(NAME deploy_faults_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy_faults_test.sh $<TARGET_FILE:ptgraph>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(deploy_faults_test PROPERTIES LABELS "tools;deploy" TIMEOUT 1200
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
