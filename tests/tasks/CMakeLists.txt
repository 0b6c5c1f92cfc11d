# Each task of tasks/ alone: constructed with its channels, stepped
# synchronously, what it published asserted.
hsim_test(test_tasks LABEL unit SOURCES test_tasks.cpp test_test_faults.cpp test_history.cpp test_data_path_doc.cpp LIBS hsim_tasks hsim_config)
