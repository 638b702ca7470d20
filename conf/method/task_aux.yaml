# Task + auxiliary rewards and hybrid actions, no curriculum: the object is free from the start.
name: task_aux
learn: true
curriculum: {type: none}
