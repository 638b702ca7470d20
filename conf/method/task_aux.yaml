name: task_aux
